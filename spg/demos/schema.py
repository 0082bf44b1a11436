"""The demonstration file format: a pydantic-validated JSON file with PNG keyframes beside it.

Layout of one demonstration folder: ``demo.json`` plus ``keyframe_XX_rgb.png`` (8-bit RGB) and
``keyframe_XX_depth.png`` (16-bit, millimetres) for every keyframe XX. A malformed file raises
``DemoFileError`` naming the file and the failing field, e.g.
``demo.json: keyframes.2.objects.0.box: expected 5 numbers``.
"""

from __future__ import annotations

import json
from pathlib import Path
from types import MappingProxyType
from typing import Annotated, Any, Callable, Literal, Mapping

import numpy as np
from PIL import Image
from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    ValidationError,
    field_validator,
    model_validator,
)
from pydantic_core import ErrorDetails, PydanticCustomError

from spg.core.errors import SpgError
from spg.core.files import write_text_atomic
from spg.core.types import Box, ObjectState, Pose, Scene
from spg.ground.demonstration import Demonstration, GeneratorInfo, KeyframeImages

FORMAT_NAME: Literal["spg-demonstration"] = "spg-demonstration"
FORMAT_VERSION: Literal[1] = 1
_DIGITS = 6


class DemoFileError(SpgError, ValueError):
    """A demonstration file that cannot be read: the message names the file and the field."""

    def __init__(self, path: Path | str, field: str, message: str) -> None:
        self.path, self.field = str(path), field
        super().__init__(f"{path}: {field + ': ' if field else ''}{message}")


def _vector(n: int) -> Callable[[Any], Any]:
    """A before-validator accepting a list of exactly n numbers, with a readable error otherwise."""

    def check(v: Any) -> Any:
        """Accept a list of n numbers."""
        if not isinstance(v, (list, tuple)) or len(v) != n:
            raise PydanticCustomError("vector", f"expected {n} numbers")
        if any(isinstance(x, bool) or not isinstance(x, (int, float)) for x in v):
            raise PydanticCustomError("vector", f"expected {n} numbers")
        return list(v)

    return check


Vec3Field = Annotated[list[float], BeforeValidator(_vector(3))]
QuatField = Annotated[list[float], BeforeValidator(_vector(4))]
BoxField = Annotated[list[float], BeforeValidator(_vector(5))]


class _Model(BaseModel):
    """Strict models: no type coercion, unknown keys ignored (for forward compatibility)."""

    model_config = ConfigDict(strict=True, extra="ignore", frozen=True)


class ObjectModel(_Model):
    """One object in one keyframe."""

    id: int
    color: str
    shape: str
    box: BoxField
    position: Vec3Field
    orientation: QuatField


class ImagesModel(_Model):
    """File names (relative to the JSON file) of one keyframe's RGB and depth images."""

    rgb: str
    depth: str


class KeyframeModel(_Model):
    """One settled state S_t."""

    objects: list[ObjectModel]
    images: ImagesModel | None = None

    @field_validator("objects")
    @classmethod
    def _unique_ids(cls, objs: list[ObjectModel]) -> list[ObjectModel]:
        """Object ids are unique within a keyframe."""
        ids = [o.id for o in objs]
        if len(set(ids)) != len(ids):
            raise PydanticCustomError("ids", "object ids must be unique")
        return objs


class GeneratorModel(_Model):
    """How the demonstration was generated (diagnostics; learners must not read it)."""

    program_source: str
    call: str
    placements: list[Vec3Field]
    noise: str = ""


class DemonstrationModel(_Model):
    """The whole demonstration file."""

    format: Literal["spg-demonstration"] = FORMAT_NAME
    format_version: Literal[1]
    instruction: str
    seed: int = 0
    edge: float = Field(gt=0.0)
    start_head: Vec3Field
    start_head_box: BoxField
    keyframes: list[KeyframeModel] = Field(min_length=1)
    generator: GeneratorModel | None = None

    @model_validator(mode="after")
    def _images_all_or_none(self) -> DemonstrationModel:
        """Either every keyframe has images or none has."""
        with_images = {k.images is not None for k in self.keyframes}
        if len(with_images) > 1:
            raise PydanticCustomError("images", "either every keyframe has images or none has")
        return self


# ----- conversion -----


def _r(values: Any) -> list[float]:
    """Floats rounded for a compact file."""
    return [round(float(v), _DIGITS) + 0.0 for v in values]


def to_model(demo: Demonstration) -> DemonstrationModel:
    """The file model of a demonstration."""
    images: list[ImagesModel | None] = [ImagesModel(rgb=i.rgb, depth=i.depth) for i in demo.images]
    if not images:
        images = [None] * len(demo.keyframes)
    if len(images) != len(demo.keyframes):
        raise ValueError(f"{len(demo.images)} image pairs for {len(demo.keyframes)} keyframes")
    frames = [
        KeyframeModel(
            objects=[
                ObjectModel(
                    id=o.id,
                    color=o.color,
                    shape=o.shape,
                    box=_r(o.box.as_tuple()),
                    position=_r(o.pose.position),
                    orientation=_r(o.pose.orientation),
                )
                for o in scene.objects
            ],
            images=img,
        )
        for scene, img in zip(demo.keyframes, images)
    ]
    gen = demo.generator
    gen_model = (
        None
        if gen is None
        else GeneratorModel(
            program_source=gen.program_source,
            call=gen.call,
            placements=[_r(p) for p in gen.placements],
            noise=gen.noise,
        )
    )
    return DemonstrationModel(
        format_version=FORMAT_VERSION,
        instruction=demo.instruction,
        seed=demo.seed,
        edge=demo.edge,
        start_head=_r(demo.start_head),
        start_head_box=_r(demo.start_head_box.as_tuple()),
        keyframes=frames,
        generator=gen_model,
    )


def vec3_of(v: list[float]) -> tuple[float, float, float]:
    """A validated 3-vector as a tuple."""
    x, y, z = v
    return (x, y, z)


def quat_of(v: list[float]) -> tuple[float, float, float, float]:
    """A validated quaternion (x, y, z, w) as a tuple."""
    x, y, z, w = v
    return (x, y, z, w)


def from_model(m: DemonstrationModel) -> Demonstration:
    """The in-memory demonstration of a validated file model."""

    def scene(k: KeyframeModel) -> Scene:
        """The Scene of one keyframe model."""
        return Scene(
            tuple(
                ObjectState(
                    o.id, o.color, o.shape, Box(*o.box), Pose(vec3_of(o.position), quat_of(o.orientation))
                )
                for o in k.objects
            )
        )

    images = tuple(KeyframeImages(k.images.rgb, k.images.depth) for k in m.keyframes if k.images is not None)
    gen = (
        None
        if m.generator is None
        else GeneratorInfo(
            m.generator.program_source,
            m.generator.call,
            tuple(vec3_of(p) for p in m.generator.placements),
            m.generator.noise,
        )
    )
    return Demonstration(
        instruction=m.instruction,
        start_head=vec3_of(m.start_head),
        start_head_box=Box(*m.start_head_box),
        edge=m.edge,
        keyframes=tuple(scene(k) for k in m.keyframes),
        images=images,
        generator=gen,
        seed=m.seed,
    )


# ----- files -----


def write_atomic(path: Path, text: str) -> None:
    """Write text via a temporary file in the same folder and os.replace."""
    write_text_atomic(path, text)


def _is_leaf(value: Any) -> bool:
    """Whether a JSON value fits on one line: scalars, lists of scalars, flat objects of those."""

    def flat(v: Any) -> bool:
        """A scalar or a list of scalars."""
        return not isinstance(v, (dict, list)) or (
            isinstance(v, list) and all(not isinstance(x, (dict, list)) for x in v)
        )

    return flat(value) or (isinstance(value, dict) and all(flat(v) for v in value.values()))


def _format(value: Any, level: int = 0) -> str:
    """Indented JSON whose leaves (an object, a box, a position) stay on one line each."""
    if _is_leaf(value):
        return json.dumps(value, separators=(", ", ": "))
    pad, inner = " " * level, " " * (level + 1)
    if isinstance(value, dict):
        items = [f"{inner}{json.dumps(k)}: {_format(v, level + 1)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{pad}}}" if items else "{}"
    items = [inner + _format(v, level + 1) for v in value]
    return "[\n" + ",\n".join(items) + f"\n{pad}]" if items else "[]"


def dump_json(demo: Demonstration) -> str:
    """The file text: indented JSON with one line per object, box or position."""
    return _format(to_model(demo).model_dump(mode="json")) + "\n"


def save_demonstration(demo: Demonstration, path: Path | str) -> Path:
    """Write the demonstration's JSON file atomically; the path written."""
    path = Path(path)
    write_atomic(path, dump_json(demo))
    return path


_MESSAGES: Mapping[str, str | None] = MappingProxyType(
    {
        "missing": "missing field",
        "float_type": "expected a number",
        "int_type": "expected an integer",
        "string_type": "expected a string",
        "list_type": "expected a list",
        "model_type": "expected an object",
        "dict_type": "expected an object",
        "literal_error": None,
    }
)


def describe_error(err: ErrorDetails) -> tuple[str, str]:
    """(field path, message) of one pydantic error."""
    loc = ".".join(str(p) for p in err["loc"])
    kind = err["type"]
    if kind == "json_invalid":
        return "", "not valid JSON: " + str(err.get("ctx", {}).get("error", err["msg"]))
    if kind == "literal_error" and loc == "format_version":
        return loc, f"unsupported format version {err.get('input')!r} (this SPG reads {FORMAT_VERSION})"
    if kind == "model_type" and not loc:
        return "", "expected a JSON object at the top level"
    ctx = err.get("ctx", {})
    if kind == "too_short":
        return loc, f"expected at least {ctx.get('min_length')} item(s), got {ctx.get('actual_length')}"
    if kind == "greater_than":
        return loc, f"must be greater than {ctx.get('gt')}"
    return loc, _MESSAGES.get(kind) or err["msg"]


def file_error(
    path: Path, err: ValidationError, describe: Callable[[ErrorDetails], tuple[str, str]] = describe_error
) -> DemoFileError:
    """The DemoFileError of a failed validation: the first problem's field and message, and how many more."""
    field, message = describe(err.errors(include_url=False)[0])
    more = err.error_count() - 1
    return DemoFileError(
        path, field, message + (f" (and {more} more problem{'s' * (more > 1)})" if more else "")
    )


def load_demonstration(path: Path | str, check_images: bool = True) -> Demonstration:
    """Read and validate a demonstration file; DemoFileError (path + field) when it is malformed."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as err:
        raise DemoFileError(path, "", f"cannot read the file ({err.__class__.__name__}: {err})") from None
    if IMAGES_ONLY_MARK in text and _observations(text) == "images":
        raise DemoFileError(
            path,
            "observations",
            "an images-only demonstration (no objects): read it with spg.demos.images_schema."
            "read_demonstration_file, or through perception (spg learn / curriculum / eval do)",
        )
    try:
        model = DemonstrationModel.model_validate_json(text)
    except ValidationError as err:
        raise file_error(path, err) from None
    if check_images:
        for i, k in enumerate(model.keyframes):
            for kind in ("rgb", "depth"):
                name = getattr(k.images, kind) if k.images is not None else None
                if name is not None and not (path.parent / name).is_file():
                    raise DemoFileError(
                        path, f"keyframes.{i}.images.{kind}", f"image file {name!r} not found"
                    )
    return from_model(model)


IMAGES_ONLY_MARK = '"observations"'


def _observations(text: str) -> str | None:
    """The top-level "observations" value of a JSON text, if it is a JSON object holding one."""
    try:
        data = json.loads(text)
    except ValueError:
        return None
    return data.get("observations") if isinstance(data, dict) else None


# ----- images -----


def image_names(index: int) -> KeyframeImages:
    """File names of keyframe `index`'s images."""
    return KeyframeImages(f"keyframe_{index:02d}_rgb.png", f"keyframe_{index:02d}_depth.png")


def save_keyframe_images(folder: Path, index: int, rgb: np.ndarray, depth: np.ndarray) -> KeyframeImages:
    """Write one keyframe's RGB (8-bit) and depth (16-bit millimetres) PNGs; their names."""
    folder.mkdir(parents=True, exist_ok=True)
    names = image_names(index)
    Image.fromarray(np.ascontiguousarray(rgb, dtype=np.uint8)).save(folder / names.rgb, optimize=False)
    mm = np.clip(np.round(np.asarray(depth, dtype=np.float64) * 1000.0), 0, 65535).astype(np.uint16)
    Image.fromarray(mm).save(folder / names.depth)
    return names


def load_keyframe_images(demo_path: Path | str, images: KeyframeImages) -> tuple[np.ndarray, np.ndarray]:
    """One keyframe's RGB (HxWx3 uint8) and depth (HxW float32 metres) from beside the demo file."""
    folder = Path(demo_path).parent
    rgb = np.asarray(Image.open(folder / images.rgb).convert("RGB"), dtype=np.uint8)
    depth = np.asarray(Image.open(folder / images.depth), dtype=np.float32) / 1000.0
    return rgb, depth
