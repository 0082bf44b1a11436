"""One episode: lay out a scene for a task, execute a concept call in the simulator, observe."""

from __future__ import annotations

import ast
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Mapping, Protocol, Sequence, runtime_checkable

import numpy as np

from spg.core.types import BlockSpec, ExecutionTrace, Scene, Vec3
from spg.demos.synthetic import footprint
from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, ExecutionError, Interpreter, parse_call
from spg.lang.interpreter import Selector, symbolic_filter
from spg.lang.program import CallExpr
from spg.world.config import WorldConfig
from spg.world.scenes import SceneError, choose_start_within, distractor_kinds, scatter_blocks
from spg.world.sim_builder import SimBuilder
from spg.world.tabletop import TabletopEnv

if TYPE_CHECKING:
    from spg.core.movers import HeadMover

Region = Callable[[float, float], bool]
"""Which block centres (x, y in m) a layout may use, e.g. where a robot arm reaches."""


@runtime_checkable
class ArmWorkspace(Protocol):
    """The Region of a robot arm that can also say where a loose block leaves the arm room to reach it.

    An arm reaches a block from its base: its forearm passes over what stands between, so a
    loose block in the "shadow" of a tall structure cannot be picked (spg.robot.workspace).
    """

    def __call__(self, x: float, y: float) -> bool:
        """Whether a block centred at (x, y) (m) may lie there."""
        ...

    def around(self, structure: Sequence[Vec3]) -> Region:
        """The region for loose blocks once `structure` (block centres, m) is built."""
        ...


def loose_region(region: Region | None, structure: Sequence[Vec3]) -> Region | None:
    """Where loose blocks may lie beside `structure` (block centres, m): `region`, narrowed if it is an arm's."""
    return region.around(structure) if isinstance(region, ArmWorkspace) else region


@dataclass(frozen=True)
class Layout:
    """A scene to build in: the head's start and every block's initial placement."""

    start: Vec3
    blocks: tuple[BlockSpec, ...]


@dataclass(frozen=True)
class EpisodeResult:
    """What executing one call did: initial and final scenes and the primitive trace."""

    call: str
    edge: float
    initial: Scene
    final: Scene
    trace: ExecutionTrace
    error: str = ""

    @property
    def all_supported(self) -> bool:
        """Every placement came to rest where it was put."""
        return all(p.supported for p in self.trace.placements)


def task_of_call(call: CallExpr) -> TaskSpec:
    """Concept, integer sizes and filter attributes of a call like staircase(5, filter('red','cube'))."""
    node = call.node
    values = [_int_literal(a) for a in node.args] + [_int_literal(k.value) for k in node.keywords]
    sizes = tuple(v for v in values if v is not None)
    color, shape = "any", "any"
    for sub in ast.walk(node):
        if isinstance(sub, ast.Call) and isinstance(sub.func, ast.Name) and sub.func.id == "filter":
            vals = [a.value for a in sub.args if isinstance(a, ast.Constant)]
            vals += [k.value.value for k in sub.keywords if isinstance(k.value, ast.Constant)]
            if vals:
                color = str(vals[0] or "any")
            if len(vals) > 1:
                shape = str(vals[1] or "any")
    return TaskSpec(call.concept, sizes or (1,), str(color), str(shape))


def _int_literal(node: ast.expr) -> int | None:
    """The value of an integer literal such as 3 or -2, else None."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        inner = _int_literal(node.operand)
        return None if inner is None else -inner
    if isinstance(node, ast.Constant) and isinstance(node.value, int) and not isinstance(node.value, bool):
        return node.value
    return None


def layout_for(
    concepts: Mapping[str, ConceptDef],
    call: CallExpr,
    rng: np.random.Generator,
    config: WorldConfig = WorldConfig(),
    n_distractors: int = 6,
    spare: int = 2,
    region: Region | None = None,
) -> Layout:
    """A random scene with enough blocks for the call, distractors, and a free footprint.

    With `region`, the structure and every block lie where region(x, y) holds.
    """
    task = task_of_call(call)
    cells = _footprint_of(concepts, call, config.edge)
    e = config.edge
    try:
        start = choose_start_within(rng, config, cells, region)
    except SceneError as err:
        raise SceneError(f"{call.concept}: {err}") from None
    keep_out = [(start[0] + c[0] * e, start[1] + c[1] * e, 0.0) for c in cells]
    built = [(start[0] + c[0] * e, start[1] + c[1] * e, start[2] + c[2] * e) for c in cells]
    kinds = [(_concrete(task.color, rng, "color"), _concrete(task.shape, rng, "shape"))] * (
        len(cells) + spare
    )
    kinds += distractor_kinds(rng, n_distractors, kinds[0])
    order = rng.permutation(len(kinds))
    where = loose_region(region, built)
    return Layout(start, scatter_blocks(rng, config, [kinds[i] for i in order], keep_out, where=where))


def _footprint_of(
    concepts: Mapping[str, ConceptDef], call: CallExpr, edge: float
) -> list[tuple[int, int, int]]:
    """Cells the call fills on an unlimited lattice, ignoring its filter."""
    t = task_of_call(call)
    return footprint(concepts, TaskSpec(t.concept, t.sizes, "any", "any"), edge) if t.sizes else []


def _concrete(value: str, rng: np.random.Generator, what: str) -> str:
    """'any' becomes a random concrete attribute so the scene can be built."""
    from spg.world.config import COLORS, SHAPES

    if value not in ("any", "", "block", "blocks"):
        return value
    pool = COLORS if what == "color" else SHAPES
    return pool[int(rng.integers(len(pool)))]


def run_episode(
    concepts: Mapping[str, ConceptDef],
    call_text: str,
    layout: Layout,
    config: WorldConfig = WorldConfig(),
    seed: int = 0,
    env: TabletopEnv | None = None,
    png: str | Path | None = None,
    head_mover: HeadMover | None = None,
    selector_for: Callable[[Any], Selector] | None = None,
) -> EpisodeResult:
    """Execute a call in the PyBullet world over the layout; errors end the run, recorded.

    With `png`, a close-up picture of the final scene framing what was placed is saved too.
    `selector_for(env)`: how `filter` selects in this environment (default: the simulator's
    attributes; spg.perception.selector.GroundedSelector grounds it on rendered images).
    """
    call = parse_call(call_text, concepts)
    own = env is None
    sim = TabletopEnv(config) if env is None else env
    try:
        initial = sim.reset(seed=seed, blocks=layout.blocks)
        selector = symbolic_filter if selector_for is None else selector_for(sim)
        interp = Interpreter(concepts, SimBuilder(sim, layout.start, mover=head_mover), selector=selector)
        error = ""
        try:
            trace = interp.run(call)
        except ExecutionError as err:
            error = str(err)
            trace = ExecutionTrace(tuple(interp.trace), tuple(interp.placements))
        result = EpisodeResult(call_text, config.edge, initial, sim.observe(), trace, error)
        if png is not None:
            save_closeup(sim, result, Path(png), config)
        return result
    finally:
        if own:
            sim.close()


def save_closeup(
    sim: TabletopEnv,
    result: EpisodeResult,
    path: Path,
    config: WorldConfig,
    size: tuple[int, int] = (640, 480),
) -> Path:
    """Render the final scene with a camera framing the placed blocks (the whole table if none)."""
    from PIL import Image

    from spg.world.tabletop import closeup_camera

    pts = np.array([p.final for p in result.trace.placements]) if result.trace.placements else None
    if pts is None:
        centre, extent = (0.0, 0.0, 0.0), 2 * config.table_half_x
    else:
        lo, hi = pts.min(axis=0) - config.edge, pts.max(axis=0) + config.edge
        c = (lo + hi) / 2
        centre, extent = (
            (float(c[0]), float(c[1]), float(max(c[2], config.edge))),
            float(np.max(hi - lo)) * 1.2,
        )
    cam = closeup_camera(centre, extent, config.camera, width=size[0], height=size[1])
    rgb = sim.render(camera=cam)[0]
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(rgb).save(path)
    return path


def run_lattice_episode(
    concepts: Mapping[str, ConceptDef],
    call_text: str,
    layout: Layout,
    config: WorldConfig = WorldConfig(),
) -> EpisodeResult:
    """Execute a call on the analytic lattice (no physics): exact, for fast checks and tests."""
    from spg.demos.synthetic import observe
    from spg.lang.builder import ObjectInfo
    from spg.world.geometry import Camera
    from spg.world.lattice import LatticeBuilder

    camera, e = Camera(config.camera), config.edge
    positions = {b.id: b.position for b in layout.blocks}
    yaws = {b.id: b.yaw for b in layout.blocks}
    initial = observe(layout.blocks, positions, yaws, camera, e)
    builder = LatticeBuilder(
        [ObjectInfo(b.id, b.color, b.shape) for b in layout.blocks],
        positions,
        layout.start,
        e,
        (config.table_half_x, config.table_half_y),
    )
    interp = Interpreter(concepts, builder)
    error = ""
    try:
        trace = interp.run(parse_call(call_text, concepts))
    except ExecutionError as err:
        error = str(err)
        trace = ExecutionTrace(tuple(interp.trace), tuple(interp.placements))
    for p in trace.placements:
        positions[p.object_id] = p.final
        yaws[p.object_id] = 0.0
    return EpisodeResult(
        call_text, e, initial, observe(layout.blocks, positions, yaws, camera, e), trace, error
    )
