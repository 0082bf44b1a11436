"""Detection measured on held-out random scenes: precision, recall, 3-D error, time per keyframe.

Conditions: clean renders, camera noise (Gaussian depth noise in mm, RGB noise) and a changed
light direction, so robustness is a number beside the clean one.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from spg.perception.detect import DetectorConfig, detect_blocks
from spg.perception.evaluate import FrameScore, match_detections
from spg.perception.scenes import SceneRecipe, random_scene, visible_pixels
from spg.world.config import WorldConfig
from spg.world.tabletop import LIGHT_DIRECTION, TabletopEnv


@dataclass(frozen=True)
class Condition:
    """How a keyframe is observed: depth noise (m, std), RGB noise (std, 0-255), light direction."""

    name: str = "clean"
    depth_noise: float = 0.0
    rgb_noise: float = 0.0
    light: tuple[float, float, float] = LIGHT_DIRECTION


CONDITIONS: dict[str, Condition] = {
    "clean": Condition(),
    "noise": Condition("noise", depth_noise=0.001, rgb_noise=6.0),
    "light": Condition("light", light=(-0.7, 0.2, 0.7)),
}


VISIBILITY_STEPS = (1, 5, 10, 20)


@dataclass(frozen=True)
class DetectionSummary:
    """Aggregate over keyframes: counts, precision, recall (all blocks / visible ones), errors (mm).

    `recall` is over every block, hidden ones included; `recall_visible` over the
    `visible_blocks`, those with at least `min_visible` pixels in the instance mask (one pixel by
    default: a block no pixel of which is seen can only be inferred, e.g. under a block standing
    on it). `recall_by_visibility`: (pixels, recall over the blocks with at least that many).
    """

    condition: str
    frames: int
    blocks: int
    visible_blocks: int
    detections: int
    true_positives: int
    false_positives: int
    precision: float
    recall: float
    recall_visible: float
    median_error_mm: float
    p95_error_mm: float
    ms_per_frame: float
    ms_per_frame_20: float
    recall_by_visibility: tuple[tuple[int, float], ...] = ()


def observe(
    env: TabletopEnv, condition: Condition, rng: np.random.Generator
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Render RGB, depth and the instance mask under a condition (noise drawn from `rng`)."""
    rgb, depth, mask = env.render(light_direction=condition.light)
    if condition.depth_noise > 0:
        depth = (depth + rng.normal(0.0, condition.depth_noise, depth.shape)).astype(np.float32)
    if condition.rgb_noise > 0:
        noisy = rgb.astype(np.float64) + rng.normal(0.0, condition.rgb_noise, rgb.shape)
        rgb = np.clip(np.round(noisy), 0, 255).astype(np.uint8)
    return rgb, depth, mask


def measure_detection(
    seeds: range,
    condition: Condition = Condition(),
    config: WorldConfig = WorldConfig(),
    recipe: SceneRecipe = SceneRecipe(),
    detector: DetectorConfig = DetectorConfig(),
    min_visible: int = 1,
    on_frame: Callable[[int], None] | None = None,
) -> DetectionSummary:
    """Detect blocks on one random scene per seed; a block counts as visible with >= min_visible pixels."""
    scores: list[FrameScore] = []
    times: list[tuple[int, float]] = []
    with TabletopEnv(config) as env:
        for seed in seeds:
            rng = np.random.default_rng([seed, 11])
            truth = env.reset(seed, random_scene(rng, config, recipe))
            _rgb, depth, mask = observe(env, condition, rng)
            t0 = time.perf_counter()
            dets = detect_blocks(depth, config.camera, config.edge, detector)
            times.append((len(truth.objects), time.perf_counter() - t0))
            scores.append(match_detections(truth, dets, config.edge, visible_pixels(mask, truth.ids)))
            if on_frame is not None:
                on_frame(seed)
    matches = [m for s in scores for m in s.matches]
    tp = sum(m.detection is not None for m in matches)
    fp = sum(s.false_positives for s in scores)
    vis = [m for m in matches if m.visible_pixels >= min_visible]
    errs = np.array([m.error for m in matches if m.detection is not None]) * 1000.0
    near20 = [t for n, t in times if 15 <= n <= 25] or [t for _n, t in times]
    return DetectionSummary(
        condition.name,
        len(scores),
        len(matches),
        len(vis),
        tp + fp,
        tp,
        fp,
        tp / max(tp + fp, 1),
        tp / max(len(matches), 1),
        sum(m.detection is not None for m in vis) / max(len(vis), 1),
        float(np.median(errs)) if len(errs) else float("nan"),
        float(np.percentile(errs, 95)) if len(errs) else float("nan"),
        1000.0 * float(np.mean([t for _n, t in times])),
        1000.0 * float(np.mean(near20)),
        tuple(
            (
                t,
                sum(m.detection is not None for m in matches if m.visible_pixels >= t)
                / max(sum(m.visible_pixels >= t for m in matches), 1),
            )
            for t in VISIBILITY_STEPS
        ),
    )
