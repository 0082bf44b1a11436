"""Executors: make the scene hold a Goal. A name-keyed registry (goal-conditioned planning plugs in here).

- `teleport`: PyBullet; every slot's block is placed at its target in build order (teleport
  placements, the physics settles after each), starting from the given scene.
- `lattice`: the analytic lattice (no physics), exact and fast, for tests and dry runs.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Sequence

from spg.agent.goal import Goal
from spg.core.registry import Registry
from spg.core.types import BlockSpec, PlacementRecord, Scene, Vec3
from spg.lang.builder import ObjectInfo
from spg.world.config import WorldConfig

if TYPE_CHECKING:
    from spg.world.placer import Placer
    from spg.world.tabletop import TabletopEnv


@dataclass(frozen=True)
class Move:
    """One pick-and-place: which block, from where to where it came to rest (m)."""

    object_id: int
    source: Vec3
    destination: Vec3


@dataclass(frozen=True)
class Execution:
    """What an executor did: initial and final scenes, placements, moves, and an error if it failed."""

    initial: Scene
    final: Scene
    placements: tuple[PlacementRecord, ...]
    moves: tuple[Move, ...]
    error: str = ""
    goal: Goal | None = None  # the goal as built, when a planner chose blocks and place (spg.goal)
    words: tuple[str, ...] = ()  # the plan in words, one move each

    @property
    def all_supported(self) -> bool:
        """Every placement came to rest where it was put."""
        return all(p.supported for p in self.placements)


Executor = Callable[[Goal, Sequence[BlockSpec], WorldConfig, int, "Path | None"], Execution]


def teleport_executor(
    goal: Goal,
    blocks: Sequence[BlockSpec],
    world: WorldConfig,
    seed: int = 0,
    png: Path | None = None,
    placer: Placer | None = None,
) -> Execution:
    """Place every slot's block at its target in PyBullet, in build order, from the given scene.

    blocks: the scene; world: its configuration (edge, table); seed: recorded; png: a close-up
    picture; placer: what brings each block (default: teleporting; spg.robot has an arm).
    """
    from spg.lang import ExecutionError
    from spg.world.tabletop import TabletopEnv

    with TabletopEnv(world, placer=placer) as env:
        initial = env.reset(seed=seed, blocks=blocks)
        placements: list[PlacementRecord] = []
        moves: list[Move] = []
        error = ""
        for slot in goal.slots:
            before = env.position(slot.object_id)
            try:
                out = env.place(slot.object_id, slot.target)
            except ExecutionError as err:  # e.g. an arm's grasp failed twice
                error = f"block {slot.object_id} (slot {slot.index}): {err}"
                break
            placements.append(
                PlacementRecord(slot.object_id, slot.target, out.final, out.supported, out.reason)
            )
            moves.append(Move(slot.object_id, before, out.final))
            if not out.supported:
                error = f"block {slot.object_id} (slot {slot.index}): {out.reason}"
                break
        final = env.observe()
        if png is not None:
            save_picture(env, [*goal.context, *(p.final for p in placements)], png, world)
    return Execution(initial, final, tuple(placements), tuple(moves), error)


def save_picture(
    env: TabletopEnv,
    points: Sequence[Vec3],
    path: Path,
    world: WorldConfig,
    size: tuple[int, int] = (640, 480),
) -> Path:
    """Render the scene with a camera framing the given points (m): the structure and what it refers to."""
    import numpy as np
    from PIL import Image

    from spg.world.tabletop import closeup_camera

    pts = np.array(points, dtype=float).reshape(-1, 3)
    if not len(pts):
        centre, extent = (0.0, 0.0, 0.0), 2 * world.table_half_x
    else:
        lo, hi = pts.min(axis=0) - world.edge, pts.max(axis=0) + world.edge
        c = (lo + hi) / 2
        centre = (float(c[0]), float(c[1]), float(max(c[2], world.edge)))
        extent = float(np.max(hi - lo)) * 1.2
    cam = closeup_camera(centre, extent, world.camera, width=size[0], height=size[1])
    rgb = env.render(camera=cam)[0]
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(rgb).save(path)
    return path


def lattice_executor(
    goal: Goal, blocks: Sequence[BlockSpec], world: WorldConfig, seed: int = 0, png: Path | None = None
) -> Execution:
    """Place every slot's block at its target on the analytic lattice (support checked geometrically)."""
    from spg.demos.synthetic import observe
    from spg.world.geometry import Camera
    from spg.world.lattice import LatticeBuilder

    del seed, png
    camera, e = Camera(world.camera), world.edge
    positions = {b.id: b.position for b in blocks}
    yaws = {b.id: b.yaw for b in blocks}
    initial = observe(blocks, positions, yaws, camera, e)
    builder = LatticeBuilder(
        [ObjectInfo(b.id, b.color, b.shape) for b in blocks],
        positions,
        goal.start,
        e,
        (world.table_half_x, world.table_half_y),
    )
    now = dict(positions)
    placements: list[PlacementRecord] = []
    moves: list[Move] = []
    error = ""
    for slot in goal.slots:
        out = builder.place(slot.object_id, slot.target)
        placements.append(PlacementRecord(slot.object_id, slot.target, out.final, out.supported, out.reason))
        moves.append(Move(slot.object_id, now[slot.object_id], out.final))
        if not out.supported:
            error = f"block {slot.object_id} (slot {slot.index}): {out.reason}"
            break
        now[slot.object_id] = out.final
        yaws[slot.object_id] = 0.0
    return Execution(initial, observe(blocks, now, yaws, camera, e), tuple(placements), tuple(moves), error)


EXECUTORS: Registry[Executor] = Registry("executor")
EXECUTORS.register("teleport", teleport_executor)
EXECUTORS.register("lattice", lattice_executor)
