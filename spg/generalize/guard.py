"""The generalisation guard: a candidate must also make sense at sizes nobody demonstrated.

Demonstrations show a few sizes (3, 4, 5); a program can reproduce them and still be wrong
elsewhere (`for i in range(n - 2)` plus a fixed tail builds three blocks at n = 1). Before a
program is accepted it runs, on an unlimited lattice, at every size 1 … largest demonstrated +
`beyond` — for a concept with several size parameters at every combination of them (each one
from 1 to its largest demonstrated value + `beyond_multi`). At each it must execute without
error, every placed block must stand (be supported), the blocks must form one connected
structure (cells touching by a face, an edge or a corner) where the demonstrated sizes do (a
fence of blocks a cell apart is not held to it), and growing any one size by one
(the others fixed) must place more blocks.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from typing import Mapping, Sequence

from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, ExecutionError, Interpreter, InterpreterConfig, parse_call
from spg.world.lattice import LatticeBuilder

Sizes = tuple[int, ...]
Cell = tuple[int, int, int]


@dataclass(frozen=True)
class GuardConfig:
    """How far the guard looks past the largest demonstrated size (every size from 1).

    `beyond`: for one size parameter; `beyond_multi`: for each of several (their grid grows as
    the product). `edge`: block edge length in metres of the lattice the program runs on;
    `max_steps`: the interpreter's step limit per run.
    """

    beyond: int = 3
    beyond_multi: int = 2
    edge: float = 0.05
    max_steps: int = 100_000


@dataclass(frozen=True)
class SizeBuild:
    """What the program builds at one size: blocks placed, how many do not stand, any error.

    `parts`: connected pieces of the structure (1 when connected, 0 when empty); `cells`: the
    cells filled, sorted (to compare two programs).
    """

    sizes: Sizes
    blocks: int
    unsupported: int = 0
    error: str = ""
    seen: bool = False
    parts: int = 1
    cells: tuple[Cell, ...] = ()

    def describe(self, params: Sequence[str]) -> str:
        """A short line such as `n=6: 21 blocks` (with the problem, if any)."""
        where = ", ".join(f"{p}={s}" for p, s in zip(params, self.sizes))
        what = f"{self.blocks} block{'s' if self.blocks != 1 else ''}"
        if self.error:
            what += f", fails: {self.error}"
        elif self.unsupported:
            what += f", {self.unsupported} not standing"
        elif self.parts > 1:
            what += f" in {self.parts} separate pieces"
        return f"{where}: {what}"


@dataclass(frozen=True)
class GuardReport:
    """The guard's verdict on one program: ok, why not, and every size it ran."""

    ok: bool
    reason: str
    builds: tuple[SizeBuild, ...]

    @property
    def unseen(self) -> tuple[SizeBuild, ...]:
        """The builds at sizes that no demonstration showed."""
        return tuple(b for b in self.builds if not b.seen)


def connected_parts(cells: Sequence[Cell]) -> int:
    """How many pieces the cells form, two cells touching when no coordinate differs by more than 1."""
    left = set(cells)
    parts = 0
    while left:
        parts += 1
        todo = [left.pop()]
        while todo:
            x, y, z = todo.pop()
            for d in itertools.product((-1, 0, 1), repeat=3):
                n = (x + d[0], y + d[1], z + d[2])
                if n in left:
                    left.remove(n)
                    todo.append(n)
    return parts


def build_at(
    concept: ConceptDef, library: Mapping[str, ConceptDef], sizes: Sizes, config: GuardConfig
) -> SizeBuild:
    """Run `concept(sizes)` on an unlimited lattice: blocks placed, unsupported ones, error, cells."""
    concepts = {**library, concept.name: concept}
    builder = LatticeBuilder.unlimited(config.edge)
    interp = Interpreter(concepts, builder, InterpreterConfig(max_steps=config.max_steps))
    try:
        trace = interp.run(parse_call(TaskSpec(concept.name, sizes, "any", "any").call_text(), concepts))
        records, error = trace.placements, ""
    except ExecutionError as err:
        records, error = tuple(interp.placements), str(err)
    cells = tuple(sorted(builder.cell_of(r.final) for r in records))
    return SizeBuild(
        sizes,
        len(records),
        sum(1 for r in records if not r.supported),
        error,
        parts=connected_parts(cells),
        cells=cells,
    )


def size_grid(seen: Sequence[Sizes], config: GuardConfig) -> list[Sizes]:
    """Every size the guard runs: 1 … max + beyond (one parameter), or the grid over several."""
    arity = len(seen[0])
    beyond = config.beyond if arity == 1 else config.beyond_multi
    tops = [max(s[a] for s in seen) + beyond for a in range(arity)]
    return list(itertools.product(*(range(1, t + 1) for t in tops)))


def check_generalisation(
    concept: ConceptDef,
    library: Mapping[str, ConceptDef],
    seen: Sequence[Sizes],
    config: GuardConfig = GuardConfig(),
) -> GuardReport:
    """Run the program over the guard's sizes; it must execute, stand, hold together and grow."""
    if not seen:
        return GuardReport(True, "", ())
    params = concept.size_params
    seen_set = {tuple(s) for s in seen}
    builds: dict[Sizes, SizeBuild] = {}
    problems: list[str] = []
    grid = size_grid([tuple(s) for s in seen], config)
    runs = {sz: build_at(concept, library, sz, config) for sz in grid}
    # One piece is required where the demonstrated sizes are one piece each (a fence of blocks a
    # cell apart is many pieces at every size, and is not held to it).
    whole = all(runs[sz].parts <= 1 for sz in seen_set if sz in runs)
    for sz in grid:
        b = runs[sz]
        b = builds[sz] = SizeBuild(
            b.sizes, b.blocks, b.unsupported, b.error, sz in seen_set, b.parts, b.cells
        )
        if b.error or b.unsupported or (whole and b.parts > 1):
            problems.append(b.describe(params))
        for a in range(len(sz)):
            if sz[a] == 1:
                continue
            prev = builds[sz[:a] + (sz[a] - 1,) + sz[a + 1 :]]
            if not prev.error and not b.error and b.blocks <= prev.blocks:
                problems.append(f"{b.describe(params)}, no more than at {prev.describe(params)}")
    ordered = tuple(sorted(builds.values(), key=lambda x: x.sizes))
    if problems:
        return GuardReport(False, "; ".join(problems[:3]), ordered)
    return GuardReport(True, "", ordered)
