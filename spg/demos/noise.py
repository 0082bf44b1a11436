"""Noisy demonstrations: jittered boxes, a dropped keyframe, an occluded block, one block put one cell off.

Box jitter and the dropped keyframe are applied to a recorded demonstration; the wrong
placement is chosen here on the structure's lattice cells and carried out in the simulator by
the generator (so every frame stays a physically settled state). All of it is seeded and
described in ``generator.noise``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from spg.core.types import Box, Scene
from spg.ground.alignment import moved_objects
from spg.ground.demonstration import Demonstration

Cell = tuple[int, int, int]
_SIDES: tuple[tuple[int, int, int], ...] = ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0))


@dataclass(frozen=True)
class NoiseConfig:
    """Which noise to add: box jitter sigma (fraction of box size / edge), drop a keyframe, misplace a block."""

    box_jitter: float = 0.0
    drop_keyframe: bool = False
    wrong_placement: bool = False

    @property
    def any(self) -> bool:
        """Whether any noise is asked for."""
        return self.box_jitter > 0.0 or self.drop_keyframe or self.wrong_placement

    @classmethod
    def parse(cls, text: str) -> NoiseConfig:
        """Read 'jitter=0.05,drop,wrong' (any subset, comma separated; '' or 'none' is no noise)."""
        out = cls()
        for raw in text.split(","):
            item = raw.strip().lower()
            if item in ("", "none"):
                continue
            key, _, value = item.partition("=")
            if key in ("jitter", "box_jitter"):
                try:
                    sigma = float(value or "0.05")
                except ValueError:
                    raise ValueError(f"noise {item!r}: the jitter sigma must be a number") from None
                if sigma < 0:
                    raise ValueError(f"noise {item!r}: the jitter sigma must be >= 0")
                out = dataclasses.replace(out, box_jitter=sigma)
            elif key in ("drop", "drop_keyframe"):
                out = dataclasses.replace(out, drop_keyframe=True)
            elif key in ("wrong", "wrong_placement"):
                out = dataclasses.replace(out, wrong_placement=True)
            else:
                raise ValueError(f"unknown noise {item!r} (expected jitter=SIGMA, drop, wrong)")
        return out


def choose_wrong_placement(cells: Sequence[Cell], rng: np.random.Generator) -> tuple[int, Cell] | None:
    """A placement step and the neighbouring cell to put it in instead, keeping the structure buildable.

    The block must have nothing planned on top of it; the new cell is a horizontal neighbour
    outside the structure that is supported (on the table, or on a block placed earlier).
    If no block qualifies, a top block goes onto the table beside its column instead.
    """
    index = {c: i for i, c in enumerate(cells)}
    options: list[tuple[int, Cell]] = []
    fallback: list[tuple[int, Cell]] = []
    for i, (x, y, z) in enumerate(cells):
        if (x, y, z + 1) in index:
            continue
        for dx, dy, _ in _SIDES:
            new = (x + dx, y + dy, z)
            below = (new[0], new[1], z - 1)
            if new in index:
                continue
            if z == 0 or index.get(below, len(cells)) < i:
                options.append((i, new))
            elif (new[0], new[1], 0) not in index:
                fallback.append((i, (new[0], new[1], 0)))
    pool = options or fallback
    if not pool:
        return None
    return pool[int(rng.integers(len(pool)))]


def _jitter_box(box: Box, sigma: float, edge: float, rng: np.random.Generator) -> Box:
    """A box with each side moved by N(0, sigma * size) and the depth by N(0, sigma * edge)."""
    w, h = box.x2 - box.x1, box.y2 - box.y1
    x = sorted((box.x1 + rng.normal(0.0, sigma * w), box.x2 + rng.normal(0.0, sigma * w)))
    y = sorted((box.y1 + rng.normal(0.0, sigma * h), box.y2 + rng.normal(0.0, sigma * h)))
    return Box(
        float(x[0]), float(y[0]), float(x[1]), float(y[1]), float(box.d + rng.normal(0.0, sigma * edge))
    )


def jitter_boxes(
    demo: Demonstration, sigma: float, placed: Sequence[int], rng: np.random.Generator
) -> Demonstration:
    """Jitter, in every keyframe, the boxes of the blocks placed by then (`placed` in placement order)."""
    frames = []
    for t, scene in enumerate(demo.keyframes):
        done = set(placed[:t])
        objs = tuple(
            dataclasses.replace(o, box=_jitter_box(o.box, sigma, demo.edge, rng)) if o.id in done else o
            for o in scene.objects
        )
        frames.append(Scene(objs))
    return dataclasses.replace(demo, keyframes=tuple(frames))


def hide_block(demo: Demonstration, rng: np.random.Generator) -> tuple[Demonstration, tuple[int, int] | None]:
    """Occlusion: remove one placed block from one intermediate keyframe; the demo and (frame, id)."""
    g = len(demo.keyframes)
    if g < 3:
        return demo, None
    k = int(rng.integers(1, g - 1))
    frame = demo.keyframes[k]
    placed = moved_objects(demo.keyframes[0], frame, demo.edge)
    if not placed:
        return demo, None
    oid = placed[int(rng.integers(len(placed)))]
    hidden = Scene(tuple(o for o in frame.objects if o.id != oid))
    frames = demo.keyframes[:k] + (hidden,) + demo.keyframes[k + 1 :]
    return dataclasses.replace(demo, keyframes=frames), (k, oid)


def drop_keyframe(demo: Demonstration, rng: np.random.Generator) -> tuple[Demonstration, int | None]:
    """Remove one random intermediate keyframe (never S0 or the last); the demo and the index dropped."""
    g = len(demo.keyframes)
    if g < 3:
        return demo, None
    k = int(rng.integers(1, g - 1))
    frames = demo.keyframes[:k] + demo.keyframes[k + 1 :]
    images = demo.images[:k] + demo.images[k + 1 :] if demo.images else demo.images
    return dataclasses.replace(demo, keyframes=frames, images=images), k


def apply_recorded_noise(
    demo: Demonstration,
    noise: NoiseConfig,
    placed: Sequence[int],
    rng: np.random.Generator,
) -> tuple[Demonstration, list[str], int | None]:
    """Apply box jitter and the dropped keyframe to a recorded demo: the demo, notes, index dropped."""
    notes: list[str] = []
    dropped = None
    if noise.box_jitter > 0.0:
        demo = jitter_boxes(demo, noise.box_jitter, placed, rng)
        notes.append(f"box_jitter(sigma={noise.box_jitter:g})")
    if noise.drop_keyframe:
        demo, dropped = drop_keyframe(demo, rng)
        notes.append(
            f"drop_keyframe(index={dropped})"
            if dropped is not None
            else "drop_keyframe(skipped: too few keyframes)"
        )
    return demo, notes, dropped
