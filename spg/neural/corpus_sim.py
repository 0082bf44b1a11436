"""The twin-tower corpus recorded through PyBullet: the lattice layout, replayed with physics.

Every frame is the physically settled scene (blocks' boxes projected from their actual poses);
the head boxes stay the lattice's (the head is abstract). About 50 ms per demonstration on one
core, so 5 000 take ~4 minutes: the lattice source is the default.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from spg.core.types import BlockSpec, Scene, Vec3
from spg.neural.corpus import ARRAYS, DERIVED, CorpusConfig, TwinTowerCorpus, assemble
from spg.neural.corpus_gen import generate_lattice
from spg.parallel import ParallelConfig, run_all
from spg.world.config import COLORS, SHAPES, WorldConfig


@dataclass(frozen=True)
class ReplayJob:
    """Demonstrations [first, first + len(demos)) of the corpus to replay in one worker (picklable).

    demos: per demonstration its blocks and its placements (object row, target centre in m).
    """

    world: WorldConfig
    seed: int
    first: int
    demos: tuple[tuple[tuple[BlockSpec, ...], tuple[tuple[int, Vec3], ...]], ...]


@dataclass(frozen=True)
class ReplayResult:
    """Settled frames of one job: per demonstration, per frame, (positions, boxes) of its blocks."""

    frames: tuple[tuple[np.ndarray, ...], ...]
    boxes: tuple[tuple[np.ndarray, ...], ...]
    supported: tuple[tuple[bool, ...], ...]


def replay_job(job: ReplayJob) -> ReplayResult:
    """A worker's entry point: replay some demonstrations with physics (seeds from their index)."""
    from spg.world.tabletop import TabletopEnv

    frames, boxes, supported = [], [], []
    with TabletopEnv(job.world) as env:
        for j, (specs, steps) in enumerate(job.demos):
            scenes = [env.reset(job.seed * 100_003 + job.first + j, specs)]
            ok = []
            for obj, target in steps:
                ok.append(env.place(obj, target).supported)
                scenes.append(env.observe())
            frames.append(tuple(_rows(s, len(specs), "position") for s in scenes))
            boxes.append(tuple(_rows(s, len(specs), "box") for s in scenes))
            supported.append(tuple(ok))
    return ReplayResult(tuple(frames), tuple(boxes), tuple(supported))


def generate_sim(
    config: CorpusConfig, parallel: ParallelConfig = ParallelConfig(), chunk: int = 100
) -> TwinTowerCorpus:
    """Replay the seeded lattice corpus in the simulator and record the settled frames.

    The demonstrations are replayed in chunks of `chunk` by the `parallel` runner; each one's
    physics depends only on its own blocks and seed, so the corpus is the same whatever the workers.
    """
    lattice = generate_lattice(dataclasses.replace(config, source="lattice"))
    positions = np.array(lattice.frame_positions, dtype=np.float32)
    boxes = np.array(lattice.frame_boxes, dtype=np.float32)
    placed = np.array(lattice.placed_box, dtype=np.float32)
    supported = np.ones(len(placed), bool)
    demos = []
    for i in range(lattice.n_demos):
        f0, nb = int(lattice.frame_offsets[i]), int(lattice.n_blocks[i])
        specs = tuple(
            BlockSpec(
                b,
                COLORS[lattice.block_color[i, b]],
                SHAPES[lattice.block_shape[i, b]],
                _vec(lattice.frame_positions[f0, b]),
                float(lattice.block_yaw[i, b]),
            )
            for b in range(nb)
        )
        steps = tuple(
            (int(lattice.step_object[s]), _vec(lattice.target[s]))
            for s in range(int(lattice.step_offsets[i]), int(lattice.step_offsets[i + 1]))
        )
        demos.append((specs, steps))
    jobs = [
        ReplayJob(config.world, config.seed, a, tuple(demos[a : a + chunk]))
        for a in range(0, len(demos), chunk)
    ]
    for job, result in zip(jobs, run_all(replay_job, jobs, parallel)):
        for j in range(len(job.demos)):
            i = job.first + j
            f0, nb, s0 = int(lattice.frame_offsets[i]), int(lattice.n_blocks[i]), int(lattice.step_offsets[i])
            for k in range(len(result.frames[j])):
                positions[f0 + k, :nb] = result.frames[j][k]
                boxes[f0 + k, :nb] = result.boxes[j][k]
            for k, (obj, _target) in enumerate(job.demos[j][1]):
                supported[s0 + k] = result.supported[j][k]
                placed[s0 + k] = boxes[f0 + k + 1, obj]
    replayed = {
        "placed_box": placed,
        "step_supported": supported,
        "frame_boxes": boxes,
        "frame_positions": positions,
    }
    parts = {name: getattr(lattice, name) for name in ARRAYS if name not in DERIVED and name not in replayed}
    return assemble(config, {**parts, **replayed})


def _vec(row: np.ndarray) -> Vec3:
    """A 3-vector of plain floats."""
    return (float(row[0]), float(row[1]), float(row[2]))


def _rows(scene: Scene, n: int, what: str) -> np.ndarray:
    """A Scene's block positions (n x 3) or boxes (n x 5), row = object id."""
    out = np.zeros((n, 3 if what == "position" else 5), np.float32)
    for obj in scene.objects:
        out[obj.id] = obj.pose.position if what == "position" else obj.box.as_tuple()
    return out
