"""Images-only demonstration files: RGB-D keyframes and the camera, nothing the simulator knows.

``demo.json`` holds ``"observations": "images"``, the instruction, the block edge, the camera's
intrinsics (``fov_deg``, ``width``, ``height``, ``near``, ``far``) and extrinsics (``eye``,
``target``, ``up``), the head's start as an image box ``(x1, y1, x2, y2, d)`` and per keyframe
the RGB and depth PNG names. Objects, ids, attributes, poses and boxes are not allowed (a key
holding them is an error naming the field), so a learner reading this file must go through
perception.
"""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from pydantic import ConfigDict, Field, ValidationError
from pydantic_core import ErrorDetails

from spg.core.types import Box
from spg.demos.schema import (
    BoxField,
    DemoFileError,
    GeneratorModel,
    ImagesModel,
    Vec3Field,
    _format,
    _Model,
    _observations,
    describe_error,
    file_error,
    load_demonstration,
    write_atomic,
)
from spg.ground.demonstration import Demonstration, GeneratorInfo, ImagesDemonstration, KeyframeImages
from spg.world.config import CameraConfig

OBSERVATIONS: tuple[str, ...] = ("scene", "images")
_DIGITS = 6


class _Closed(_Model):
    """Unknown keys are errors: ground truth must not ride along in an images-only file."""

    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)


class CameraModel(_Closed):
    """The camera: extrinsics (eye, target, up; metres, world frame) and intrinsics (fov, size, clip)."""

    eye: Vec3Field
    target: Vec3Field
    up: Vec3Field
    fov_deg: float = Field(gt=0.0, lt=180.0)
    width: int = Field(gt=0)
    height: int = Field(gt=0)
    near: float = Field(gt=0.0)
    far: float = Field(gt=0.0)


class ImagesKeyframeModel(_Closed):
    """One keyframe: only its images."""

    images: ImagesModel


class ImagesDemonstrationModel(_Closed):
    """The whole images-only demonstration file."""

    format: Literal["spg-demonstration"] = "spg-demonstration"
    format_version: Literal[1]
    observations: Literal["images"]
    instruction: str
    seed: int = 0
    edge: float = Field(gt=0.0)
    camera: CameraModel
    start_head_box: BoxField
    keyframes: list[ImagesKeyframeModel] = Field(min_length=1)
    generator: GeneratorModel | None = None


def _r(values: tuple[float, ...]) -> list[float]:
    """Floats rounded for a compact file."""
    return [round(float(v), _DIGITS) + 0.0 for v in values]


def images_only(demo: Demonstration, camera: CameraConfig) -> ImagesDemonstration:
    """The images-only view of a rendered demonstration: its images, camera, instruction, head box."""
    if len(demo.images) != len(demo.keyframes):
        raise ValueError(
            f"an images-only demonstration needs every keyframe rendered ({len(demo.images)} images "
            f"for {len(demo.keyframes)} keyframes)"
        )
    gen = demo.generator
    return ImagesDemonstration(
        instruction=demo.instruction,
        start_head_box=demo.start_head_box,
        edge=demo.edge,
        camera=camera,
        images=demo.images,
        generator=None if gen is None else GeneratorInfo(gen.program_source, gen.call, (), gen.noise),
        seed=demo.seed,
    )


def dump_images_json(demo: ImagesDemonstration) -> str:
    """The file text of an images-only demonstration."""
    c = demo.camera
    gen = demo.generator
    model = ImagesDemonstrationModel(
        format_version=1,
        observations="images",
        instruction=demo.instruction,
        seed=demo.seed,
        edge=demo.edge,
        camera=CameraModel(
            eye=_r(c.eye),
            target=_r(c.target),
            up=_r(c.up),
            fov_deg=float(c.fov_deg),
            width=c.width,
            height=c.height,
            near=float(c.near),
            far=float(c.far),
        ),
        start_head_box=_r(demo.start_head_box.as_tuple()),
        keyframes=[ImagesKeyframeModel(images=ImagesModel(rgb=i.rgb, depth=i.depth)) for i in demo.images],
        generator=None
        if gen is None
        else GeneratorModel(program_source=gen.program_source, call=gen.call, placements=[], noise=gen.noise),
    )
    return _format(model.model_dump(mode="json")) + "\n"


def save_images_demonstration(demo: ImagesDemonstration, path: Path) -> Path:
    """Write an images-only demonstration file atomically; the path written."""
    write_atomic(path, dump_images_json(demo))
    return path


def _describe(err: ErrorDetails) -> tuple[str, str]:
    """(field, message) of one validation error, with ground-truth keys named as such."""
    if err["type"] == "extra_forbidden":
        loc = ".".join(str(p) for p in err["loc"])
        return loc, "not allowed in an images-only demonstration (it holds only images and the camera)"
    return describe_error(err)


def load_images_demonstration(path: Path, check_images: bool = True) -> ImagesDemonstration:
    """Read and validate an images-only demonstration; DemoFileError (path + field) when malformed."""
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise DemoFileError(path, "", f"cannot read the file ({err.__class__.__name__}: {err})") from None
    try:
        m = ImagesDemonstrationModel.model_validate_json(text)
    except ValidationError as err:
        raise file_error(path, err, _describe) from None
    if check_images:
        for i, k in enumerate(m.keyframes):
            for kind in ("rgb", "depth"):
                name = getattr(k.images, kind)
                if not (path.parent / name).is_file():
                    raise DemoFileError(
                        path, f"keyframes.{i}.images.{kind}", f"image file {name!r} not found"
                    )
    c = m.camera
    gen = m.generator
    return ImagesDemonstration(
        instruction=m.instruction,
        start_head_box=Box(*m.start_head_box),
        edge=m.edge,
        camera=CameraConfig(
            (c.eye[0], c.eye[1], c.eye[2]),
            (c.target[0], c.target[1], c.target[2]),
            (c.up[0], c.up[1], c.up[2]),
            c.fov_deg,
            c.width,
            c.height,
            c.near,
            c.far,
        ),
        images=tuple(KeyframeImages(k.images.rgb, k.images.depth) for k in m.keyframes),
        generator=None if gen is None else GeneratorInfo(gen.program_source, gen.call, (), gen.noise),
        seed=m.seed,
    )


def is_images_only(path: Path) -> bool:
    """Whether a demonstration file declares "observations": "images" (unreadable files: False)."""
    try:
        return _observations(path.read_text(encoding="utf-8")) == "images"
    except (OSError, UnicodeDecodeError):
        return False


def read_demonstration_file(path: Path) -> Demonstration | ImagesDemonstration:
    """Either kind of demonstration file, validated."""
    return load_images_demonstration(path) if is_images_only(path) else load_demonstration(path)
