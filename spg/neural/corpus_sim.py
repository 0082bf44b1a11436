"""The twin-tower corpus recorded through PyBullet: the lattice layout, replayed with physics.

Every frame is the physically settled scene (blocks' boxes projected from their actual poses);
the head boxes stay the lattice's (the head is abstract). About 50 ms per demonstration on one
core, so 5 000 take ~4 minutes: the lattice source is the default.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from spg.core.types import BlockSpec, Scene, Vec3
from spg.neural.corpus import CorpusConfig, TwinTowerCorpus, assemble
from spg.neural.corpus_gen import generate_lattice
from spg.world.config import COLORS, SHAPES


def generate_sim(config: CorpusConfig) -> TwinTowerCorpus:
    """Replay the seeded lattice corpus in the simulator and record the settled frames."""
    from spg.world.tabletop import TabletopEnv

    lattice = generate_lattice(dataclasses.replace(config, source="lattice"))
    positions = np.array(lattice.frame_positions, dtype=np.float32)
    boxes = np.array(lattice.frame_boxes, dtype=np.float32)
    placed = np.array(lattice.placed_box, dtype=np.float32)
    supported = np.ones(len(placed), bool)
    with TabletopEnv(config.world) as env:
        for i in range(lattice.n_demos):
            f0, nb = int(lattice.frame_offsets[i]), int(lattice.n_blocks[i])
            specs = [
                BlockSpec(
                    b,
                    COLORS[lattice.block_color[i, b]],
                    SHAPES[lattice.block_shape[i, b]],
                    _vec3(lattice.frame_positions[f0, b]),
                    float(lattice.block_yaw[i, b]),
                )
                for b in range(nb)
            ]
            _record(env.reset(config.seed * 100_003 + i, specs), positions[f0], boxes[f0])
            for k, s in enumerate(range(int(lattice.step_offsets[i]), int(lattice.step_offsets[i + 1]))):
                obj = int(lattice.step_object[s])
                out = env.place(obj, _vec3(lattice.target[s]))
                supported[s] = out.supported
                _record(env.observe(), positions[f0 + k + 1], boxes[f0 + k + 1])
                placed[s] = boxes[f0 + k + 1, obj]
    parts = {
        name: getattr(lattice, name)
        for name in (
            "heights",
            "side",
            "start",
            "n_blocks",
            "block_color",
            "block_shape",
            "block_yaw",
            "step_offsets",
            "frame_offsets",
            "step_demo",
            "step_index",
            "step_object",
            "step_ref",
            "step_direction",
            "step_action",
            "head_before",
            "head_after",
            "target",
        )
    }
    return assemble(
        config,
        dict(
            parts, placed_box=placed, step_supported=supported, frame_boxes=boxes, frame_positions=positions
        ),
    )


def _record(scene: Scene, positions: np.ndarray, boxes: np.ndarray) -> None:
    """Write a Scene's block positions and boxes into one frame's rows (ids are row indices)."""
    for obj in scene.objects:
        positions[obj.id] = obj.pose.position
        boxes[obj.id] = obj.box.as_tuple()


def _vec3(row: np.ndarray) -> Vec3:
    """One (3,) row of a position array (m) as a Vec3."""
    x, y, z = (float(v) for v in row)
    return (x, y, z)
