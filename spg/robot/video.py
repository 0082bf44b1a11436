"""A video of a build: frames rendered from the camera while the arm works, written with imageio."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from spg.core.errors import BadInputError
from spg.core.files import atomic_target
from spg.world.config import CameraConfig
from spg.world.tabletop import TabletopEnv

VIDEO_SUFFIXES = (".gif", ".mp4")


def check_video_path(path: Path) -> Path:
    """`path` if it ends in .gif or .mp4, else a BadInputError naming the flag."""
    if path.suffix.lower() not in VIDEO_SUFFIXES:
        raise BadInputError(f"--video {path}: the file must end in .gif or .mp4")
    return path


class VideoRecorder:
    """Collects RGB frames of an environment; `write` encodes them (GIF with Pillow, MP4 with ffmpeg).

    `camera` is the view (default: the scene camera), `size` (width, height) in pixels,
    `max_frames` a cap (later frames are dropped evenly so a long build stays a short file).
    """

    def __init__(
        self, camera: CameraConfig | None = None, size: tuple[int, int] = (320, 240), max_frames: int = 400
    ) -> None:
        self.camera = camera
        self.size = size
        self.max_frames = max_frames
        self.frames: list[np.ndarray] = []

    def __call__(self, env: TabletopEnv) -> None:
        """Render one frame of `env` now."""
        self.frames.append(env.render(self.size[0], self.size[1], camera=self.camera)[0])

    def write(self, path: Path, fps: float = 20.0) -> Path:
        """Encode the frames to `path` (.gif or .mp4) atomically at `fps` frames per second."""
        import imageio.v3 as iio

        check_video_path(path)
        if not self.frames:
            raise BadInputError(f"--video {path}: nothing was rendered (no block was placed)")
        frames = self.frames
        if len(frames) > self.max_frames:
            keep = np.linspace(0, len(frames) - 1, self.max_frames).round().astype(int)
            frames = [frames[i] for i in keep]
        suffix = path.suffix.lower()
        with atomic_target(path, suffix=suffix) as tmp:
            if suffix == ".gif":
                iio.imwrite(tmp, np.stack(frames), extension=".gif", duration=1000.0 / fps, loop=0)
            else:
                iio.imwrite(tmp, np.stack(frames), extension=".mp4", plugin="FFMPEG", fps=fps)
        return path
