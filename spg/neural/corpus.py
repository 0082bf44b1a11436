"""The pre-training corpus: "twin towers" built by step-by-step pick-and-place instructions.

Paper App. "Dataset for Pre-training": 5k demonstrations of two adjacent towers, each step an
instruction ("put the red cube on top of the blue cube"), the head box before, the direction,
the head box after, the primitive action (one of POLICY_ACTIONS) and the scene before/after.
Arrays are ragged-flattened with offsets (steps, frames) and padded over blocks (NaN boxes).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from spg.core.files import atomic_target
from spg.core.types import Direction
from spg.neural.boxes import analytic_on_table
from spg.parallel import ParallelConfig
from spg.world.config import COLORS, SHAPES, CameraConfig, WorldConfig

CORPUS_VERSION = "spg-twin-towers/1"
DIRECTIONS: tuple[Direction, ...] = tuple(Direction)
KEEP_ACTION = len(DIRECTIONS)  # index of keep_at_head in POLICY_ACTIONS
SIDES: tuple[Direction, ...] = (Direction.RIGHT, Direction.LEFT, Direction.BACK, Direction.FRONT)
_RELATION = {
    Direction.TOP: "on top of",
    Direction.RIGHT: "to the right of",
    Direction.LEFT: "to the left of",
    Direction.BACK: "behind",
    Direction.FRONT: "in front of",
}
ARRAYS = (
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
    "placed_box",
    "target",
    "step_supported",
    "instruction",
    "frame_boxes",
    "frame_positions",
    "frame_on_table",
)
# The arrays `assemble` derives from the others (not generated).
DERIVED: tuple[str, ...] = ("instruction", "frame_on_table")


class CorpusError(ValueError):
    """A corpus file is missing, unreadable or of another version."""


@dataclass(frozen=True)
class CorpusConfig:
    """How to generate the corpus: size, seed, tower heights, distractors, world, source."""

    n_demos: int = 5000
    seed: int = 0
    min_height: int = 1
    max_height: int = 5
    n_distractors: int = 4
    world: WorldConfig = WorldConfig()
    source: str = "lattice"

    def to_dict(self) -> dict[str, Any]:
        """Plain-JSON form."""
        return asdict(self)

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> CorpusConfig:
        """Inverse of `to_dict`."""
        data = dict(data)
        data["world"] = world_from_dict(data["world"])
        return cls(**data)


def world_from_dict(data: dict[str, Any]) -> WorldConfig:
    """Rebuild a WorldConfig from its `asdict` form (lists back to tuples)."""
    w = dict(data)
    cam: dict[str, Any] = {
        k: tuple(v) if isinstance(v, list) else v for k, v in dict(w.pop("camera")).items()
    }
    return WorldConfig(camera=CameraConfig(**cam), **w)


@dataclass(frozen=True, eq=False)
class TwinTowerCorpus:
    """Demos (N), their steps (M, flattened) and frames (F = M + N, scene before each step + final)."""

    config: CorpusConfig
    heights: np.ndarray  # (N, 2) tower heights
    side: np.ndarray  # (N,) Direction index of tower 2 relative to tower 1
    start: np.ndarray  # (N, 3) head start (base of tower 1)
    n_blocks: np.ndarray  # (N,) blocks in the scene (towers + distractors)
    block_color: np.ndarray  # (N, B) index into COLORS, -1 padding
    block_shape: np.ndarray  # (N, B) index into SHAPES, -1 padding
    block_yaw: np.ndarray  # (N, B) initial yaw (rad) of each block about z
    step_offsets: np.ndarray  # (N+1,) demo i's steps are step_offsets[i]:step_offsets[i+1]
    frame_offsets: np.ndarray  # (N+1,) demo i's frames are frame_offsets[i]:frame_offsets[i+1]
    step_demo: np.ndarray  # (M,) demo of each step
    step_index: np.ndarray  # (M,) position of the step in its demo
    step_object: np.ndarray  # (M,) block moved
    step_ref: np.ndarray  # (M,) reference block, -1 for the first step
    step_direction: np.ndarray  # (M,) Direction index, -1 for the first step
    step_action: np.ndarray  # (M,) POLICY_ACTIONS index of the step's primitive
    head_before: np.ndarray  # (M, 5) head box before move_head
    head_after: np.ndarray  # (M, 5) head box after move_head
    placed_box: np.ndarray  # (M, 5) box of the block once placed
    target: np.ndarray  # (M, 3) world target of the step
    step_supported: np.ndarray  # (M,) the placed block came to rest at its target
    instruction: np.ndarray  # (M,) instruction text
    frame_boxes: np.ndarray  # (F, B, 5) every block's box, NaN padding
    frame_positions: np.ndarray  # (F, B, 3) every block's world position, NaN padding
    frame_on_table: np.ndarray  # (F, B) analytic label: resting on the table
    version: str = field(default=CORPUS_VERSION)

    @property
    def n_demos(self) -> int:
        """Number of demonstrations."""
        return len(self.heights)

    def instructions(self, demo: int) -> list[str]:
        """The step-by-step instruction of one demonstration."""
        return [str(s) for s in self.instruction[self.step_offsets[demo] : self.step_offsets[demo + 1]]]

    def split(self, held_out: float, seed: int) -> tuple[np.ndarray, np.ndarray]:
        """Demo indices (train, held-out), a seeded random split by demonstration."""
        order = np.random.default_rng(seed).permutation(self.n_demos)
        n_test = max(1, int(round(held_out * self.n_demos)))
        return np.sort(order[n_test:]), np.sort(order[:n_test])

    def step_mask(self, demos: np.ndarray) -> np.ndarray:
        """(M,) bool: steps belonging to these demos."""
        return np.isin(self.step_demo, demos)

    def frame_mask(self, demos: np.ndarray) -> np.ndarray:
        """(F,) bool: frames belonging to these demos."""
        counts = np.diff(self.frame_offsets)
        return np.isin(np.repeat(np.arange(self.n_demos), counts), demos)

    def initial_frames(self, demos: np.ndarray) -> np.ndarray:
        """Frame indices of the initial scene (S0) of these demos."""
        return self.frame_offsets[np.asarray(demos)]

    def save(self, path: str | Path) -> Path:
        """Write as a compressed .npz with the version tag, atomically (temp + os.replace)."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        arrays = {name: getattr(self, name) for name in ARRAYS}
        arrays["version"] = np.array(self.version)
        arrays["config"] = np.array(json.dumps(self.config.to_dict()))
        with atomic_target(path, suffix=".tmp.npz") as tmp:  # savez appends .npz to other names
            np.savez_compressed(tmp, **arrays)
        return path


def load_corpus(path: str | Path) -> TwinTowerCorpus:
    """Read a corpus file, raising CorpusError (with the path) if missing, corrupt or of another version."""
    path = Path(path)
    if not path.is_file():
        raise CorpusError(f"{path}: corpus file not found")
    try:
        with np.load(path, allow_pickle=False) as data:
            version = str(data["version"])
            if version != CORPUS_VERSION:
                raise CorpusError(f"{path}: corpus version {version!r}, expected {CORPUS_VERSION!r}")
            config = CorpusConfig.from_dict(json.loads(str(data["config"])))
            arrays = {name: data[name] for name in ARRAYS}
    except CorpusError:
        raise
    except Exception as exc:  # zip, key, json and value errors all mean the same to a caller
        raise CorpusError(f"{path}: unreadable corpus file ({type(exc).__name__}: {exc})") from None
    return TwinTowerCorpus(config=config, version=version, **arrays)


def phrase(obj: str, ref: str | None, direction: Direction | None) -> str:
    """One pick-and-place instruction, e.g. 'put the red cube on top of the blue dice'."""
    if ref is None or direction is None:
        return f"put the {obj} on the table at the start position"
    return f"put the {obj} {_RELATION[direction]} the {ref}"


def block_name(color: int, shape: int) -> str:
    """'red cube' from colour and shape indices."""
    return f"{COLORS[color]} {SHAPES[shape]}"


def build_corpus(
    config: CorpusConfig = CorpusConfig(), parallel: ParallelConfig = ParallelConfig()
) -> TwinTowerCorpus:
    """Generate the corpus from `config.source`: 'lattice' (exact, fast) or 'sim' (PyBullet, on `parallel`)."""
    if config.source == "lattice":
        from spg.neural.corpus_gen import generate_lattice

        return generate_lattice(config)
    if config.source == "sim":
        from spg.neural.corpus_sim import generate_sim

        return generate_sim(config, parallel)
    raise ValueError(f"unknown corpus source {config.source!r} (expected 'lattice' or 'sim')")


def assemble(config: CorpusConfig, parts: dict[str, np.ndarray]) -> TwinTowerCorpus:
    """Finish a corpus from generated arrays: analytic on-table labels and instruction text."""
    world = config.world
    pos = parts["frame_positions"]
    flat = pos.reshape(-1, 3)
    valid = np.isfinite(flat[:, 0])
    on_table = np.zeros(len(flat), bool)
    on_table[valid] = analytic_on_table(flat[valid], world)
    demo, obj, ref = parts["step_demo"], parts["step_object"], parts["step_ref"]
    colors, shapes, dirs = parts["block_color"], parts["block_shape"], parts["step_direction"]
    texts = [
        phrase(
            block_name(colors[d, o], shapes[d, o]),
            block_name(colors[d, r], shapes[d, r]) if r >= 0 else None,
            DIRECTIONS[k] if k >= 0 else None,
        )
        for d, o, r, k in zip(demo.tolist(), obj.tolist(), ref.tolist(), dirs.tolist())
    ]
    fields: dict[str, Any] = {
        **parts,
        "config": config,
        "frame_on_table": on_table.reshape(pos.shape[:2]),
        "instruction": np.array(texts),
    }
    return TwinTowerCorpus(**fields)
