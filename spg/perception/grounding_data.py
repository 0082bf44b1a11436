"""Labelled crops from our own renders: random scenes, detection, each detection matched to its block."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

from spg.perception.crops import CHANNELS, CROP_PX, crops_of
from spg.perception.detect import DetectorConfig, detect_blocks
from spg.perception.evaluate import match_detections
from spg.perception.measure import Condition, observe
from spg.perception.scenes import SceneRecipe, random_scene, visible_pixels
from spg.perception.shape_evidence import shape_evidence
from spg.perception.support import is_covered
from spg.world.config import SHAPES, WorldConfig
from spg.world.tabletop import TabletopEnv


@dataclass(frozen=True)
class CropSet:
    """Crops (N, 5, 16, 16) with the true colour and shape word of each, its visible pixels, and
    whether a block lies on top of it (`covered`: a lego brick's studs are then hidden, and it
    looks like a cube). `unread`: the visible pixels (in the simulator's instance mask) of each
    block matched to a detection that shows no pixel of its own (votes 0: no crop, nothing read).
    `shape_change` (when asked for): (N, len(SHAPES)), per crop and shape, the pixels that change
    when its block is drawn as that shape (spg.perception.shape_evidence), -1 at its own shape;
    empty (0 rows) otherwise. `evidence` is its fewest over the other shapes (0: the shape does
    not show), `alike` the shapes that render the same image as the block's own.
    """

    crops: np.ndarray
    colors: tuple[str, ...]
    shapes: tuple[str, ...]
    visible: np.ndarray
    covered: np.ndarray
    unread: np.ndarray = field(default_factory=lambda: np.zeros(0, np.int64))
    shape_change: np.ndarray = field(default_factory=lambda: np.zeros((0, len(SHAPES)), np.int64))

    @property
    def evidence(self) -> np.ndarray:
        """(N,) the fewest pixels that change when a crop's block is drawn as another shape."""
        changed = np.where(self.shape_change < 0, np.iinfo(np.int64).max, self.shape_change)
        return changed.min(axis=1) if len(changed) else np.zeros(0, np.int64)

    def alike(self, i: int) -> tuple[str, ...]:
        """The other shapes whose image is the image of crop i's block, pixel for pixel."""
        if len(self.shape_change) == 0:
            return ()
        return tuple(s for s, n in zip(SHAPES, self.shape_change[i]) if n == 0)


def render_crops(
    seeds: Sequence[int],
    config: WorldConfig = WorldConfig(),
    recipe: SceneRecipe = SceneRecipe(),
    condition: Condition = Condition(),
    detector: DetectorConfig = DetectorConfig(),
    on_scene: Callable[[int], None] | None = None,
    with_evidence: bool = False,
) -> CropSet:
    """Crops of the detected blocks of one random scene per seed, labelled from the simulator.

    Only detections with at least one pixel of their own (not those inferred under another block).
    `with_evidence`: also whether each block's shape shows (two more renders per block).
    """
    crops: list[np.ndarray] = []
    colors: list[str] = []
    shapes: list[str] = []
    visible: list[int] = []
    covered: list[bool] = []
    unread: list[int] = []
    change: list[list[int]] = []
    with TabletopEnv(config) as env:
        for seed in seeds:
            rng = np.random.default_rng([seed, 23])
            truth = env.reset(seed, random_scene(rng, config, recipe))
            rgb, depth, mask = observe(env, condition, rng)
            dets = detect_blocks(depth, config.camera, config.edge, detector)
            score = match_detections(truth, dets, config.edge, visible_pixels(mask, truth.ids))
            # a block known only from what stands on it shows no pixel: nothing to learn or score
            pairs = [
                (m, truth.by_id(m.object_id))
                for m in score.matches
                if m.detection is not None and dets[m.detection].votes > 0
            ]
            unread += [
                m.visible_pixels
                for m in score.matches
                if m.detection is not None and dets[m.detection].votes == 0
            ]
            if pairs:
                crops.append(
                    crops_of(
                        rgb,
                        depth,
                        config.camera,
                        config.edge,
                        [dets[m.detection] for m, _o in pairs if m.detection is not None],
                    )
                )
                colors += [o.color for _m, o in pairs]
                shapes += [o.shape for _m, o in pairs]
                visible += [m.visible_pixels for m, _o in pairs]
                covered += [
                    is_covered(o.pose.position, [t.pose.position for t in truth.objects], config.edge)
                    for _m, o in pairs
                ]
                if with_evidence:
                    changed = shape_evidence(env, [o.id for _m, o in pairs], light_direction=condition.light)
                    change += [[changed[o.id].get(sh, -1) for sh in SHAPES] for _m, o in pairs]
            if on_scene is not None:
                on_scene(seed)
    stacked = np.concatenate(crops) if crops else np.zeros((0, CHANNELS, CROP_PX, CROP_PX), np.float32)
    return CropSet(
        stacked,
        tuple(colors),
        tuple(shapes),
        np.asarray(visible),
        np.asarray(covered, bool),
        np.asarray(unread, np.int64),
        np.asarray(change, np.int64).reshape(-1, len(SHAPES)),
    )


def concat_crops(*sets: CropSet) -> CropSet:
    """One crop set holding the crops of several, in order."""
    return CropSet(
        np.concatenate([s.crops for s in sets]),
        tuple(c for s in sets for c in s.colors),
        tuple(c for s in sets for c in s.shapes),
        np.concatenate([s.visible for s in sets]),
        np.concatenate([s.covered for s in sets]).astype(bool),
        np.concatenate([s.unread for s in sets]).astype(np.int64),
        np.concatenate([s.shape_change for s in sets]).astype(np.int64),
    )
