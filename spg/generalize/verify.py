"""Verification by execution: run a candidate on a demonstration's initial scene, compare cells.

The candidate runs on the analytic lattice world built from the demonstration's first keyframe
(objects, positions, head start). What the demonstration shows is read as lattice cells: every
box it placed is back-projected through the camera and taken to the nearest cell of the head
start's lattice (the learner snaps the demonstration first, `spg.demos.snap`, so box jitter
below half an edge is gone before this). The decision is block for block:

- a demonstration is **reproduced** when the blocks the program places fill exactly the cells of
  the demonstration's final structure — every block in a cell the demonstration filled, none
  left over, none missing (so the counts agree) — every block stands and nothing fails;
- the build order does not decide: the final structure is compared as a multiset of cells.
  Whether the program also placed the blocks in the demonstration's order (step by step, the
  two blocks of a dropped keyframe in either order) is reported as `in_order`.

`score` (depth-aware box similarity of each program block with the demonstration's box in the
same cell, over the larger of the two block counts) is a diagnostic only.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from spg.core.types import Box, box_similarity
from spg.ground.alignment import filled_keyframes, moved_objects, placement_steps
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef, ExecutionError, Interpreter, InterpreterConfig, parse_call
from spg.lang.builder import ObjectInfo
from spg.world.config import WorldConfig
from spg.world.geometry import Camera
from spg.world.lattice import LatticeBuilder

Cell = tuple[int, int, int]


@dataclass(frozen=True)
class VerifyConfig:
    """How placements are compared.

    `full_credit`: for the diagnostic score, a block whose box similarity to the demonstrated box
    of its cell reaches this earns full credit (below it, similarity / full_credit).
    `world`: the camera the demonstration's boxes were observed with; `max_steps`: the
    interpreter's step limit per run.
    """

    full_credit: float = 0.5
    world: WorldConfig = field(default_factory=WorldConfig)
    max_steps: int = 100_000


@dataclass(frozen=True)
class DemoCells:
    """A demonstration read as lattice cells relative to its head start.

    `steps`: the cells placed at each keyframe transition, in order; `final`: the cells the
    moved blocks occupy in the last keyframe (sorted), with the demonstrated box of each.
    """

    steps: tuple[tuple[Cell, ...], ...]
    final: tuple[Cell, ...]
    boxes: tuple[Box, ...] = ()


@dataclass(frozen=True)
class DemoScore:
    """What one execution did on one demonstration, block for block.

    `placed` / `expected`: blocks the program placed / blocks in the demonstration's final
    structure; `missing`: demonstrated cells no program block fills; `extra`: cells the program
    filled that the demonstration did not; `unsupported`: program blocks that do not stand;
    `in_order`: the program placed the blocks in the demonstration's order; `score`: the box
    similarity diagnostic (1.0 when every block sits exactly on its demonstrated box).
    """

    score: float
    placed: int
    expected: int
    error: str = ""
    missing: tuple[Cell, ...] = ()
    extra: tuple[Cell, ...] = ()
    unsupported: int = 0
    in_order: bool = True

    @property
    def reproduced(self) -> bool:
        """Every block in its demonstrated cell, none missing or extra, all standing, no error."""
        return not (self.error or self.missing or self.extra or self.unsupported)

    def describe(self) -> str:
        """What the program did, e.g. `9 of 10 blocks in the demonstration's cells; missing (10, 0, 0)`."""
        right = self.placed - len(self.extra)
        what = f"{right} of {self.expected} blocks in the demonstration's cells"
        if self.placed != self.expected:
            what += f", {self.placed} placed"
        if self.missing:
            what += f"; missing {_cells_text(self.missing)}"
        if self.extra:
            what += f"; extra {_cells_text(self.extra)}"
        if self.unsupported:
            what += f"; {self.unsupported} not standing"
        if self.error:
            what += f"; then: {self.error}"
        return what


def _cells_text(cells: Sequence[Cell], limit: int = 4) -> str:
    """Cells as `(x, y, z)` text, at most `limit` of them."""
    shown = ", ".join(str(c) for c in cells[:limit])
    return shown + (f" and {len(cells) - limit} more" if len(cells) > limit else "")


def scene_builder(demo: Demonstration, world: WorldConfig) -> LatticeBuilder:
    """A lattice world holding the demonstration's initial objects, with its head start."""
    objs = [ObjectInfo(o.id, o.color, o.shape) for o in demo.initial.objects]
    positions = {o.id: o.pose.position for o in demo.initial.objects}
    return LatticeBuilder(
        objs, positions, demo.start_head, demo.edge, (world.table_half_x, world.table_half_y)
    )


def box_cell(box: Box, camera: Camera, start: tuple[float, float, float], edge: float) -> Cell:
    """The lattice cell (origin `start`, spacing `edge`) nearest the back-projected box."""
    p = camera.backproject(box)
    return (
        round((p[0] - start[0]) / edge),
        round((p[1] - start[1]) / edge),
        round((p[2] - start[2]) / edge),
    )


def demo_cells(demo: Demonstration, world: WorldConfig) -> DemoCells:
    """The demonstration's placements and final structure as cells of its head-start lattice."""
    camera = Camera(world.camera)
    start, edge = demo.start_head, demo.edge
    steps = tuple(tuple(box_cell(b, camera, start, edge) for b in step) for step in placement_steps(demo))
    frames = filled_keyframes(demo)
    last = frames[-1]
    boxes = [last.by_id(i).box for i in moved_objects(frames[0], last, edge)]
    pairs = sorted(((box_cell(b, camera, start, edge), b) for b in boxes), key=lambda cb: cb[0])
    return DemoCells(steps, tuple(c for c, _ in pairs), tuple(b for _, b in pairs))


def compare_cells(
    placed: Sequence[tuple[Cell, Box, bool]],
    shown: DemoCells,
    edge: float,
    full_credit: float,
    error: str = "",
) -> DemoScore:
    """Compare executed (cell, box, supported) placements, in order, with what the demonstration shows."""
    got = Counter(c for c, _, _ in placed)
    want = Counter(shown.final)
    missing = tuple(sorted((want - got).elements()))
    extra = tuple(sorted((got - want).elements()))
    unsupported = sum(1 for _, _, ok in placed if not ok)
    in_order = len(placed) == sum(len(s) for s in shown.steps)
    k = 0
    for step in shown.steps:
        if not in_order:
            break
        in_order = Counter(c for c, _, _ in placed[k : k + len(step)]) == Counter(step)
        k += len(step)
    demo_box = dict(zip(shown.final, shown.boxes))
    credit = sum(
        min(1.0, box_similarity(box, demo_box[c], edge) / full_credit) if full_credit > 0 else 1.0
        for c, box, ok in placed
        if ok and c in demo_box
    )
    denom = max(len(shown.final), len(placed) + (1 if error else 0))
    score = min(credit, float(len(shown.final))) / denom if denom else 1.0
    return DemoScore(
        score, len(placed), len(shown.final), error, missing, extra, unsupported, in_order and not error
    )


def run_on_demo(
    concepts: Mapping[str, ConceptDef],
    name: str,
    task: TaskSpec,
    demo: Demonstration,
    config: VerifyConfig,
    shown: DemoCells | None = None,
) -> DemoScore:
    """Execute `name(task sizes, filter(colour, shape))` on the demonstration's scene and compare cells."""
    shown = demo_cells(demo, config.world) if shown is None else shown
    builder = scene_builder(demo, config.world)
    camera = Camera(config.world.camera)
    interp = Interpreter(concepts, builder, InterpreterConfig(max_steps=config.max_steps))
    try:
        trace = interp.run(parse_call(task.call_text(name), concepts))
        records = trace.placements
        error = ""
    except ExecutionError as err:
        records = tuple(interp.placements)
        error = str(err)
    placed = [
        (builder.cell_of(r.final), camera.box_of_block(r.final, demo.edge), r.supported) for r in records
    ]
    return compare_cells(placed, shown, demo.edge, config.full_credit, error)
