"""Demonstrations made by hand: cells a person chose, placed in PyBullet, recorded like generated ones.

No program is involved: the person says what they build (the instruction) and where each block
goes (lattice cells relative to the head's start). Every step is checked before any physics runs
(a cell off the table, below it, already taken, with nothing under it, a block that does not
match the instruction's filter), then placed in the simulator through the same recording path as
generated demonstrations (`spg.demos.recording`); a placement the physics does not keep where it
was put is refused too. Refusals name the step and the reason; nothing is written.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from spg.core.errors import BadInputError
from spg.core.files import atomic_directory
from spg.core.types import BlockSpec, Vec3
from spg.demos.cells_file import Cell, Placements
from spg.demos.hand_scene import (
    HandScene,
    Kind,
    RecordError,
    concrete_kind,
    random_scene,
    start_clear_of,
    target_of,
)
from spg.demos.images_schema import images_only, save_images_demonstration
from spg.demos.recording import PlaceCallback, assemble_demonstration, record_episode, structure_drift
from spg.demos.schema import save_demonstration
from spg.ground.demonstration import Demonstration, GeneratorInfo
from spg.lang.program import program_name
from spg.sketch.parser import parse_instruction
from spg.sketch.types import ANY, Sketch, SketchError
from spg.world.config import WorldConfig
from spg.world.sim_builder import SimBuilder
from spg.world.tabletop import TabletopEnv


@dataclass(frozen=True)
class HandPlan:
    """A checked recording plan: the scene, and per step the block id and its target centre (world m)."""

    sketch: Sketch
    scene: HandScene
    steps: tuple[tuple[int, Cell, Vec3], ...]


def read_instruction(text: str) -> Sketch:
    """The instruction's sketch (concept, size, filter), or a bad-input error saying what is missing."""
    try:
        return parse_instruction(text)
    except SketchError as err:
        raise BadInputError(f"--instruction: {err}") from None


def matches(sketch: Sketch, color: str, shape: str) -> bool:
    """Whether a block of this colour and shape is one the instruction's filter selects."""
    return sketch.color in (ANY, color) and sketch.shape in (ANY, shape)


def _what(sketch: Sketch) -> str:
    """The filter in words: 'red cubes', 'any blocks', 'lego blocks'."""
    shape = "blocks" if sketch.shape == ANY else f"{sketch.shape}s" if sketch.shape != "dice" else "dice"
    return f"{'any' if sketch.color == ANY else sketch.color} {shape}"


def check_steps(
    sketch: Sketch,
    placements: Placements,
    scene: HandScene,
    config: WorldConfig,
    kinds: Sequence[Kind] | None = None,
    source: str = "<cells>",
) -> HandPlan:
    """Check every step before any physics and choose its block; RecordError names the first bad step.

    kinds: per step, the kind of block to take when `placements.blocks` does not say (default: the
        first free block the instruction's filter selects, in scene order).
    """
    e, hx, hy = config.edge, config.table_half_x, config.table_half_y
    where = {b.id: b.position for b in scene.blocks}
    spec = {b.id: b for b in scene.blocks}
    used: dict[int, int] = {}
    cell_step: dict[Cell, int] = {}
    steps: list[tuple[int, Cell, Vec3]] = []
    for k, cell in enumerate(placements.cells, start=1):

        def refuse(reason: str, k: int = k, cell: Cell = cell) -> RecordError:
            """The refusal of this step."""
            return RecordError(f"{source}: step {k} (cell {list(cell)}): {reason}; nothing was written")

        target = target_of(scene.start, cell, e)
        if abs(target[0]) > hx - e / 2 + 1e-6 or abs(target[1]) > hy - e / 2 + 1e-6:
            raise refuse(
                f"leaves the table: its centre ({target[0]:.3f}, {target[1]:.3f}) m lies beyond "
                f"|x| <= {hx - e / 2:.3f}, |y| <= {hy - e / 2:.3f}"
            )
        if target[2] < config.block_z - 1e-6:
            raise refuse("lies below the table top (z must be at least 0)")
        if cell in cell_step:
            raise refuse(f"overlaps the block placed at step {cell_step[cell]}")
        obj = _choose_block(sketch, placements, k, kinds, spec, used, where, e, refuse)
        for other, pos in where.items():
            if other != obj and max(abs(p - q) for p, q in zip(pos, target)) < 0.9 * e:
                raise refuse(f"overlaps block {other} ({spec[other].color} {spec[other].shape}) lying there")
        on_top = _on_top_of(obj, where, e)
        if on_top is not None:
            raise refuse(f"block {obj} cannot be taken: block {on_top} lies on top of it")
        if target[2] > config.block_z + 1e-6:
            below = (target[0], target[1], target[2] - e)
            if not any(
                o != obj and max(abs(a - b) for a, b in zip(p, below)) < 0.3 * e for o, p in where.items()
            ):
                raise refuse(
                    f"would float: nothing lies below it (cell {[cell[0], cell[1], cell[2] - 1]} is empty)"
                )
        where[obj] = target
        used[obj], cell_step[cell] = k, k
        steps.append((obj, cell, target))
    return HandPlan(sketch, scene, tuple(steps))


def _on_top_of(obj: int, where: dict[int, Vec3], edge: float) -> int | None:
    """A block resting on block `obj` (one edge above it, overlapping it), if any."""
    x, y, z = where[obj]
    for other, (a, b, c) in where.items():
        if (
            other != obj
            and abs(c - z - edge) < 0.3 * edge
            and (a - x) ** 2 + (b - y) ** 2 < (0.8 * edge) ** 2
        ):
            return other
    return None


def _choose_block(
    sketch: Sketch,
    placements: Placements,
    k: int,
    kinds: Sequence[Kind] | None,
    spec: dict[int, BlockSpec],
    used: dict[int, int],
    where: dict[int, Vec3],
    edge: float,
    refuse: Callable[[str], RecordError],
) -> int:
    """The block of step k: the one the cells file names, or the first free one of the wanted kind."""
    if placements.blocks is not None:
        obj = placements.blocks[k - 1]
        if obj not in spec:
            raise refuse(f"block {obj} is not in the scene (ids: {', '.join(map(str, sorted(spec)))})")
        if obj in used:
            raise refuse(f"block {obj} was already placed at step {used[obj]}")
        b = spec[obj]
        if not matches(sketch, b.color, b.shape):
            raise refuse(
                f"block {obj} is a {b.color} {b.shape}, but the instruction asks for {_what(sketch)}"
            )
        return obj
    want = kinds[k - 1] if kinds is not None else None
    if want is not None and not matches(sketch, *want):
        raise refuse(f"a {want[0]} {want[1]} does not match the instruction, which asks for {_what(sketch)}")
    for b in spec.values():
        free = b.id not in used and _on_top_of(b.id, where, edge) is None
        if free and matches(sketch, b.color, b.shape) and (want is None or (b.color, b.shape) == want):
            return b.id
    wanted = f"{want[0]} {want[1]}" if want is not None else _what(sketch)
    have = sum(matches(sketch, b.color, b.shape) for b in spec.values())
    raise refuse(
        f"no free {wanted} left in the scene ({have} match the instruction, {len(used)} already placed)"
    )


def record_plan(
    plan: HandPlan,
    instruction: str,
    seed: int,
    config: WorldConfig,
    image_dir: Path | None,
    source: str = "<cells>",
    env: TabletopEnv | None = None,
) -> Demonstration:
    """Place the plan's blocks in PyBullet one step at a time, keyframing (and rendering) each.

    image_dir: where the keyframe PNGs go (None: no images). A placement that does not stay where
    it was put, or a finished structure that does not stand, is a RecordError naming the step.
    """
    sim = env if env is not None else TabletopEnv(config)
    finals: list[Vec3] = []
    try:

        def drive(on_place: PlaceCallback) -> None:
            """Place each step's block at its cell; every placement must stand."""
            builder = SimBuilder(sim, plan.scene.start, on_place)
            for k, (obj, cell, target) in enumerate(plan.steps, start=1):
                outcome = builder.place(obj, target)
                if not outcome.supported:
                    raise RecordError(
                        f"{source}: step {k} (cell {list(cell)}, block {obj}): {outcome.reason}; "
                        "nothing was written"
                    )
                finals.append(outcome.final)
            drift = structure_drift(sim)
            if drift is not None:
                raise RecordError(
                    f"{source}: the finished structure does not stand (a block moved {drift:.3f} m); "
                    "nothing was written"
                )

        recording = record_episode(sim, seed, plan.scene.blocks, image_dir is not None, drive)
        # No program made it: the generator block keeps the sketch's call and the placements only.
        info = GeneratorInfo("", plan.sketch.call_text(program_name(plan.sketch.concept)), tuple(finals))
        return assemble_demonstration(sim, recording, instruction, plan.scene.start, seed, info, image_dir)
    finally:
        if env is None:
            sim.close()


def write_hand_demo(
    instruction: str,
    placements: Placements,
    out_dir: Path,
    seed: int = 0,
    scene_blocks: Sequence[BlockSpec] | None = None,
    at: tuple[float, float] | None = None,
    config: WorldConfig = WorldConfig(),
    kinds: Sequence[Kind] | None = None,
    render: bool = True,
    n_distractors: int = 6,
    source: str = "<cells>",
    images_only_file: bool = False,
) -> Path:
    """Record a hand-made demonstration into out_dir (demo.json + keyframe PNGs), atomically; its JSON path.

    scene_blocks: the blocks of a scene file (None: a seeded random scene holding enough blocks
        the instruction's filter selects, plus `n_distractors` others).
    at: the head's start (x, y) in world metres (None: random, keeping the cells on the table and
        clear of the scene's blocks).
    kinds: per step, the (colour, shape) to use (the studio's picks); default the filter's.
    images_only_file: write an images-only demonstration (RGB-D keyframes and the camera, no
        objects, poses or boxes; the same writer as `spg demos generate --observations images`),
        which a learner reads through perception. Needs `render`.
    """
    sketch = read_instruction(instruction)
    if images_only_file and not render:
        raise BadInputError(
            "--observations images: images-only demonstrations need rendered keyframes (drop --no-images)"
        )
    if out_dir.exists() and (not out_dir.is_dir() or any(out_dir.iterdir())):
        raise BadInputError(f"--out {out_dir}: already exists and is not empty; choose a new folder")
    if kinds is not None and len(kinds) != len(placements.cells):
        raise BadInputError(f"{len(kinds)} block kinds for {len(placements.cells)} cells")
    rng = np.random.default_rng(seed)
    if scene_blocks is None:
        want = list(kinds) if kinds is not None else [concrete_kind(sketch, rng)] * len(placements.cells)
        scene = random_scene(rng, config, placements.cells, want, at, n_distractors)
    else:
        start = (at[0], at[1], config.block_z) if at is not None else None
        scene = HandScene(
            start or start_clear_of(rng, config, placements.cells, scene_blocks), tuple(scene_blocks)
        )
    plan = check_steps(sketch, placements, scene, config, kinds, source)
    with atomic_directory(out_dir) as tmp:
        demo = record_plan(plan, instruction, seed, config, tmp if render else None, source)
        if images_only_file:
            save_images_demonstration(images_only(demo, config.camera), tmp / "demo.json")
        else:
            save_demonstration(demo, tmp / "demo.json")
    return out_dir / "demo.json"
