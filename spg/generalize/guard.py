"""The generalisation guard: a candidate must also make sense at sizes nobody demonstrated.

Demonstrations show a few sizes (3, 4, 5); a program can reproduce them and still be wrong
elsewhere (`for i in range(n - 2)` plus a fixed tail builds three blocks at n = 1). Before a
program is accepted it runs, on an unlimited lattice, at every size 1 … largest demonstrated + 3
(for a concept with several size parameters: each one varied in turn, the others at their
smallest demonstrated value). It must execute without error, every placed block must stand
(be supported), and a larger size must place more blocks than a smaller one.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, ExecutionError, Interpreter, InterpreterConfig, parse_call
from spg.world.lattice import LatticeBuilder

Sizes = tuple[int, ...]


@dataclass(frozen=True)
class GuardConfig:
    """How far the guard looks: `beyond` sizes past the largest demonstrated one (from size 1).

    `edge`: block edge length in metres of the lattice the program runs on; `max_steps`: the
    interpreter's step limit per run.
    """

    beyond: int = 3
    edge: float = 0.05
    max_steps: int = 100_000


@dataclass(frozen=True)
class SizeBuild:
    """What the program builds at one size: blocks placed, how many do not stand, any error."""

    sizes: Sizes
    blocks: int
    unsupported: int = 0
    error: str = ""
    seen: bool = False

    def describe(self, params: Sequence[str]) -> str:
        """A short line such as `n=6: 21 blocks` (with the problem, if any)."""
        where = ", ".join(f"{p}={s}" for p, s in zip(params, self.sizes))
        what = f"{self.blocks} block{'s' if self.blocks != 1 else ''}"
        if self.error:
            what += f", fails: {self.error}"
        elif self.unsupported:
            what += f", {self.unsupported} not standing"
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


def build_at(
    concept: ConceptDef, library: Mapping[str, ConceptDef], sizes: Sizes, config: GuardConfig
) -> SizeBuild:
    """Run `concept(sizes)` on an unlimited lattice: blocks placed, unsupported ones, error."""
    concepts = {**library, concept.name: concept}
    builder = LatticeBuilder.unlimited(config.edge)
    interp = Interpreter(concepts, builder, InterpreterConfig(max_steps=config.max_steps))
    try:
        trace = interp.run(parse_call(TaskSpec(concept.name, sizes, "any", "any").call_text(), concepts))
        records, error = trace.placements, ""
    except ExecutionError as err:
        records, error = tuple(interp.placements), str(err)
    return SizeBuild(sizes, len(records), sum(1 for r in records if not r.supported), error)


def _lines(seen: Sequence[Sizes], beyond: int) -> list[list[Sizes]]:
    """Per size parameter, the sizes 1 … max + beyond with the other parameters at their minimum."""
    arity = len(seen[0])
    lows = [min(s[a] for s in seen) for a in range(arity)]
    out = []
    for a in range(arity):
        top = max(s[a] for s in seen) + beyond
        out.append([tuple(k if i == a else lows[i] for i in range(arity)) for k in range(1, top + 1)])
    return out


def check_generalisation(
    concept: ConceptDef,
    library: Mapping[str, ConceptDef],
    seen: Sequence[Sizes],
    config: GuardConfig = GuardConfig(),
) -> GuardReport:
    """Run the program at sizes 1 … largest seen + `beyond`; it must execute, stand and grow."""
    if not seen:
        return GuardReport(True, "", ())
    params = concept.size_params
    seen_set = {tuple(s) for s in seen}
    cache: dict[Sizes, SizeBuild] = {}
    problems: list[str] = []
    for line in _lines([tuple(s) for s in seen], config.beyond):
        prev: SizeBuild | None = None
        for sz in line:
            b = cache.get(sz)
            if b is None:
                b = cache[sz] = build_at(concept, library, sz, config)
                b = cache[sz] = SizeBuild(b.sizes, b.blocks, b.unsupported, b.error, sz in seen_set)
            if b.error or b.unsupported:
                problems.append(b.describe(params))
            elif prev is not None and not prev.error and b.blocks <= prev.blocks:
                problems.append(f"{b.describe(params)}, no more than at {prev.describe(params)}")
            prev = b
    builds = tuple(sorted(cache.values(), key=lambda b: b.sizes))
    if problems:
        return GuardReport(False, "; ".join(problems[:3]), builds)
    return GuardReport(True, "", builds)
