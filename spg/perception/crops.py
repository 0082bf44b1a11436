"""Object crops for the grounding network: RGB around a detection plus the mask of its own pixels."""

from __future__ import annotations

from typing import Sequence

import numpy as np
from PIL import Image

from spg.perception.detect import Detection
from spg.perception.pointcloud import PIXEL_U, PIXEL_V

CROP_PX = 16
CHANNELS = 4


def crop_of(rgb: np.ndarray, detection: Detection, size: int = CROP_PX, scale: float = 2.2) -> np.ndarray:
    """(4, size, size) float32: RGB in [0, 1] and the detection's pixel mask, around its box.

    The window is `scale` times the box's larger side (at least `size` / 2 pixels), centred on
    the box, resampled to size x size; outside the image is black.
    """
    h, w, _ = rgb.shape
    b = detection.box
    # normalised image coordinates -> PIL pixel-edge coordinates (pixel centres at +0.5)
    cx = (b.x1 + b.x2) / 2.0 * w - PIXEL_U + 0.5
    cy = (b.y1 + b.y2) / 2.0 * h - PIXEL_V + 0.5
    side = max(scale * max((b.x2 - b.x1) * w, (b.y2 - b.y1) * h), size / 2.0)
    half = side / 2.0
    box = (cx - half, cy - half, cx + half, cy + half)
    mask = np.zeros(h * w, np.uint8)
    mask[detection.pixels] = 255
    img = Image.fromarray(np.ascontiguousarray(rgb, dtype=np.uint8))
    m = Image.fromarray(mask.reshape(h, w))
    a = np.asarray(img.transform((size, size), Image.Transform.EXTENT, box, Image.Resampling.BILINEAR))
    k = np.asarray(m.transform((size, size), Image.Transform.EXTENT, box, Image.Resampling.BILINEAR))
    out = np.empty((CHANNELS, size, size), np.float32)
    out[:3] = a.transpose(2, 0, 1) / 255.0
    out[3] = k / 255.0
    return out


def crops_of(rgb: np.ndarray, detections: Sequence[Detection], size: int = CROP_PX) -> np.ndarray:
    """(N, 4, size, size) crops of every detection."""
    if not detections:
        return np.zeros((0, CHANNELS, size, size), np.float32)
    return np.stack([crop_of(rgb, d, size) for d in detections])
