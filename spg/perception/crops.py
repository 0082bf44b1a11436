"""Object crops for the grounding network: RGB, the mask of the block's own pixels, and height.

The height channel is each pixel's height above the block's centre (from depth and the camera),
in block edges: lego studs stand out on a brick's top, which colour alone hardly shows at the
camera's resolution. Crops are the image's own pixels (no resampling): a die's pips are one or
two pixels wide.
"""

from __future__ import annotations

from typing import Sequence

import numpy as np
from PIL import Image

from spg.perception.detect import Detection
from spg.perception.pointcloud import PIXEL_U, PIXEL_V, backproject
from spg.world.config import CameraConfig

CROP_PX = 16
CHANNELS = 5


def _window(
    detection: Detection, w: int, h: int, size: int, scale: float
) -> tuple[float, float, float, float]:
    """PIL extent (pixel-edge coordinates) of the square window around a detection's box.

    scale 0: `size` image pixels on a side, on the pixel grid (the crop copies pixels, no blur).
    """
    b = detection.box
    # normalised image coordinates -> PIL pixel-edge coordinates (pixel centres at +0.5)
    cx = (b.x1 + b.x2) / 2.0 * w - PIXEL_U + 0.5
    cy = (b.y1 + b.y2) / 2.0 * h - PIXEL_V + 0.5
    if scale <= 0.0:
        x0, y0 = round(cx - size / 2.0), round(cy - size / 2.0)
        return (float(x0), float(y0), float(x0 + size), float(y0 + size))
    side = max(scale * max((b.x2 - b.x1) * w, (b.y2 - b.y1) * h), size / 2.0)
    half = side / 2.0
    return (cx - half, cy - half, cx + half, cy + half)


def crops_of(
    rgb: np.ndarray,
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    detections: Sequence[Detection],
    size: int = CROP_PX,
    scale: float = 0.0,
) -> np.ndarray:
    """(N, 5, size, size) float32 crops: RGB in [0, 1], own-pixel mask, height above the centre (edges).

    scale 0 (default): `size` x `size` image pixels around the box's centre, copied as they are
    (a block is 7-11 pixels across at this camera, and resampling would blur a die's pips).
    scale > 0: a window `scale` times the box's larger side (at least `size` / 2 pixels),
    resampled to size x size. Outside the image is black (height 0).
    """
    if not detections:
        return np.zeros((0, CHANNELS, size, size), np.float32)
    h, w, _ = rgb.shape
    z = backproject(depth, camera)[..., 2].astype(np.float32)
    mask = np.zeros(h * w, np.uint8)
    out = np.zeros((len(detections), CHANNELS, size, size), np.float32)
    for i, d in enumerate(detections):
        x0, y0, x1, y1 = _window(d, w, h, size, scale)
        # cut a small window first (PIL then resamples only that), one pixel of margin
        c0, r0 = max(int(np.floor(x0)) - 1, 0), max(int(np.floor(y0)) - 1, 0)
        c1, r1 = min(int(np.ceil(x1)) + 1, w), min(int(np.ceil(y1)) + 1, h)
        if c1 <= c0 or r1 <= r0:
            continue
        mask[d.pixels] = 255
        m2 = mask.reshape(h, w)[r0:r1, c0:c1].copy()
        mask[d.pixels] = 0
        box = (x0 - c0, y0 - r0, x1 - c0, y1 - r0)
        sub = Image.fromarray(np.ascontiguousarray(rgb[r0:r1, c0:c1], dtype=np.uint8))
        height = np.clip((z[r0:r1, c0:c1] - d.position[2]) / edge, -2.0, 2.0).astype(np.float32)
        a = np.asarray(sub.transform((size, size), Image.Transform.EXTENT, box, Image.Resampling.BILINEAR))
        k = np.asarray(
            Image.fromarray(m2).transform(
                (size, size), Image.Transform.EXTENT, box, Image.Resampling.BILINEAR
            )
        )
        hz = np.asarray(
            Image.fromarray(height, mode="F").transform(
                (size, size), Image.Transform.EXTENT, box, Image.Resampling.BILINEAR
            )
        )
        out[i, :3] = a.transpose(2, 0, 1) / 255.0
        out[i, 3] = k / 255.0
        out[i, 4] = hz
    return out
