"""A demonstration as the learner sees it: instruction, start head, settled keyframes."""

from __future__ import annotations

from dataclasses import dataclass, field

from spg.core.types import Box, Scene, Vec3
from spg.world.config import CameraConfig


@dataclass(frozen=True)
class KeyframeImages:
    """Paths (relative to the demonstration file) of one keyframe's rendered RGB and depth."""

    rgb: str
    depth: str


@dataclass(frozen=True)
class GeneratorInfo:
    """How the demonstration was made. Diagnostics only: learners must not read it."""

    program_source: str
    call: str
    placements: tuple[Vec3, ...]
    noise: str = ""


@dataclass(frozen=True)
class Demonstration:
    """Instruction, the head's start, and keyframes S0 (initial) .. Sg, one per placement."""

    instruction: str
    start_head: Vec3
    start_head_box: Box
    edge: float
    keyframes: tuple[Scene, ...]
    images: tuple[KeyframeImages, ...] = field(default_factory=tuple)
    generator: GeneratorInfo | None = field(default=None, compare=False)
    seed: int = 0

    @property
    def initial(self) -> Scene:
        """S0: the scene before anything was placed."""
        return self.keyframes[0]


@dataclass(frozen=True)
class TaskSpec:
    """What to build: a concept name, its size argument(s), and the blocks to use."""

    concept: str
    sizes: tuple[int, ...]
    color: str
    shape: str

    def call_text(self, program_name: str | None = None) -> str:
        """The grounded sketch as a call, e.g. tower(3, filter('red', 'cube'))."""
        args = ", ".join(str(s) for s in self.sizes)
        return f"{program_name or self.concept}({args}, filter('{self.color}', '{self.shape}'))"


@dataclass(frozen=True)
class ImagesDemonstration:
    """A demonstration as a camera saw it: instruction, the head's start as an image box, RGB-D keyframes.

    No objects, ids, attributes, poses or boxes: perception (`spg.perception.demos`) rebuilds the
    keyframe scenes from the images and the camera (intrinsics and extrinsics).
    """

    instruction: str
    start_head_box: Box
    edge: float
    camera: CameraConfig
    images: tuple[KeyframeImages, ...]
    generator: GeneratorInfo | None = field(default=None, compare=False)
    seed: int = 0
