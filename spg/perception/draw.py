"""Detected blocks drawn over the keyframe: boxes, the most probable colour and shape, their probabilities."""

from __future__ import annotations

from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from spg.core.files import atomic_target  # noqa: E402
from spg.perception.demos import SeenFrame  # noqa: E402
from spg.perception.grounding_net import Grounder  # noqa: E402
from spg.perception.pointcloud import PIXEL_U, PIXEL_V  # noqa: E402
from spg.world.config import RGBA  # noqa: E402


def draw_perceived(
    rgb: np.ndarray, frame: SeenFrame, grounder: Grounder, out: Path, scale: float = 3.0
) -> Path:
    """Write a PNG of `rgb` with every detection's box and label ("red cube 0.98/0.95"); the path."""
    h, w, _ = rgb.shape
    fig = plt.figure(figsize=(w * scale / 100.0, h * scale / 100.0), dpi=100)
    ax = fig.add_axes((0.0, 0.0, 1.0, 1.0))
    ax.imshow(rgb, interpolation="nearest")
    ax.set_axis_off()
    colors, shapes = grounder.config.colors, grounder.config.shapes
    for i, d in enumerate(frame.detections):
        ci = int(np.argmax(frame.color_probs[i]))
        si = int(np.argmax(frame.shape_probs[i]))
        b = d.box
        x1, y1 = b.x1 * w - PIXEL_U, b.y1 * h - PIXEL_V
        edge = RGBA.get(colors[ci], (1.0, 1.0, 1.0, 1.0))[:3]
        ax.add_patch(
            patches.Rectangle((x1, y1), (b.x2 - b.x1) * w, (b.y2 - b.y1) * h, fill=False, lw=0.8, ec=edge)
        )
        label = f"{colors[ci]} {shapes[si]} {frame.color_probs[i, ci]:.2f}/{frame.shape_probs[i, si]:.2f}"
        ax.text(
            x1,
            y1 - 0.5,
            label,
            fontsize=4.5,
            color="white",
            va="bottom",
            bbox={"facecolor": "black", "alpha": 0.55, "pad": 0.6, "lw": 0},
        )
    out.parent.mkdir(parents=True, exist_ok=True)
    with atomic_target(out) as tmp:
        fig.savefig(tmp, format="png")
    plt.close(fig)
    return out
