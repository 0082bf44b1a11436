"""Demonstrations computed on the analytic lattice (no physics): fast fixtures and ablations.

The physically simulated generator produces the same `Demonstration`; this one is exact.
"""

from __future__ import annotations

from typing import Mapping, Sequence

import numpy as np

from spg.core.types import BlockSpec, Direction, ObjectState, Pose, Scene, Vec3
from spg.ground.demonstration import Demonstration, GeneratorInfo, TaskSpec
from spg.lang import ConceptDef, Interpreter, parse_call
from spg.lang.builder import ObjectInfo, PlaceOutcome
from spg.sketch.phrasing import instruction_for
from spg.world.config import WorldConfig
from spg.world.geometry import Camera
from spg.world.lattice import LatticeBuilder
from spg.world.scenes import choose_start, distractor_kinds, scatter_blocks


def footprint(
    concepts: Mapping[str, ConceptDef], task: TaskSpec, edge: float, program: str | None = None
) -> list[tuple[int, int, int]]:
    """Lattice cells (relative to the head start) that the task's program fills, in order."""
    b = LatticeBuilder.unlimited(edge)
    Interpreter(concepts, b).run(
        parse_call(TaskSpec(task.concept, task.sizes, "any", "any").call_text(program), concepts)
    )
    return list(b.order)


def observe(
    blocks: Sequence[BlockSpec],
    positions: Mapping[int, Vec3],
    yaw0: Mapping[int, float],
    camera: Camera,
    edge: float,
) -> Scene:
    """A Scene of blocks at the given positions (blocks not moved keep their yaw)."""
    import math

    objs = []
    for b in blocks:
        p = positions[b.id]
        yaw = yaw0.get(b.id, 0.0)
        q = (0.0, 0.0, math.sin(yaw / 2), math.cos(yaw / 2))
        objs.append(ObjectState(b.id, b.color, b.shape, camera.box_of_block(p, edge, q), Pose(p, q)))
    return Scene(tuple(objs))


def lattice_demo(
    concepts: Mapping[str, ConceptDef],
    task: TaskSpec,
    rng: np.random.Generator,
    config: WorldConfig = WorldConfig(),
    n_distractors: int = 6,
    program: str | None = None,
    instruction: str | None = None,
) -> Demonstration:
    """Execute the task's program on the lattice over a random scene and record keyframes."""
    camera = Camera(config.camera)
    e = config.edge
    cells = footprint(concepts, task, e, program)
    start = choose_start(rng, config, cells)
    keep_out = [(start[0] + c[0] * e, start[1] + c[1] * e, 0.0) for c in cells]
    kinds = [(task.color, task.shape)] * len(cells) + distractor_kinds(
        rng, n_distractors, (task.color, task.shape)
    )
    order = rng.permutation(len(kinds))
    blocks = scatter_blocks(rng, config, [kinds[i] for i in order], keep_out)
    positions = {b.id: b.position for b in blocks}
    yaws = {b.id: b.yaw for b in blocks}
    builder = LatticeBuilder(
        [ObjectInfo(b.id, b.color, b.shape) for b in blocks],
        positions,
        start,
        e,
        (config.table_half_x, config.table_half_y),
    )
    frames = [observe(blocks, positions, yaws, camera, e)]
    interp = Interpreter(concepts, _Recorder(builder, blocks, positions, yaws, camera, e, frames))
    call = task.call_text(program)
    trace = interp.run(parse_call(call, concepts))
    info = GeneratorInfo(
        program_source="\n\n".join(c.source for c in concepts.values()),
        call=call,
        placements=tuple(p.final for p in trace.placements),
    )
    return Demonstration(
        instruction=instruction or instruction_for(task),
        start_head=start,
        start_head_box=camera.box_of_block(start, e),
        edge=e,
        keyframes=tuple(frames),
        generator=info,
    )


class _Recorder:
    """Wraps a LatticeBuilder and records a keyframe after every placement."""

    def __init__(
        self,
        inner: LatticeBuilder,
        blocks: Sequence[BlockSpec],
        positions: dict[int, Vec3],
        yaws: dict[int, float],
        camera: Camera,
        edge: float,
        frames: list[Scene],
    ) -> None:
        self.inner, self.blocks, self.positions, self.yaws = inner, blocks, positions, yaws
        self.camera, self.frames, self._edge = camera, frames, edge

    @property
    def edge(self) -> float:
        return self._edge

    def start_head(self) -> Vec3:
        return self.inner.start_head()

    def objects(self) -> Sequence[ObjectInfo]:
        return self.inner.objects()

    def move_head(self, head: Vec3, direction: Direction) -> Vec3:
        return self.inner.move_head(head, direction)

    def object_position(self, obj_id: int) -> Vec3:
        return self.inner.object_position(obj_id)

    def place(self, obj_id: int, at: Vec3) -> PlaceOutcome:
        out = self.inner.place(obj_id, at)
        self.positions[obj_id] = out.final
        self.yaws[obj_id] = 0.0
        self.frames.append(observe(self.blocks, self.positions, self.yaws, self.camera, self._edge))
        return out
