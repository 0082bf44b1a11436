"""The scene file (`--scene`): blocks lying on the table, as a user or a previous run left them.

Format (docs/design.md, "Scene file")::

    {"edge": 0.05, "objects": [{"id": 0, "color": "red", "shape": "cube", "position": [x, y, z],
                                "orientation": [qx, qy, qz, qw]}, ...]}

Metres in the world frame (x right, y away from the camera, z up), block centres: a block on the
table has z = edge/2, the k-th above it z = edge * (k + 1/2). `orientation` and `edge` are
optional. A RESULT.json of `spg execute` / `spg do` is accepted too: its `final_scene` is used,
so calls chain. A scene that overlaps, lies off the table or does not stand is a bad input.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

from spg.core.errors import BadInputError
from spg.core.types import BlockSpec, Quat, Scene, Vec3
from spg.demos.schema import QuatField, Vec3Field, describe_error, quat_of
from spg.world.assets import check_block
from spg.world.config import WorldConfig


class SceneFileError(BadInputError):
    """A scene file that cannot be used: the message names the file and the field."""

    def __init__(self, path: Path | str, field: str, message: str) -> None:
        self.path, self.field = str(path), field
        super().__init__(f"{path}: {field + ': ' if field else ''}{message}")


class _Model(BaseModel):
    model_config = ConfigDict(strict=True, extra="ignore", frozen=True)


class SceneObjectModel(_Model):
    """One block of a scene file."""

    id: int
    color: str
    shape: str
    position: Vec3Field
    orientation: QuatField | None = None


class SceneFileModel(_Model):
    """A whole scene file."""

    edge: float = Field(default=0.05, gt=0.0)
    objects: list[SceneObjectModel]

    @model_validator(mode="before")
    @classmethod
    def _from_result(cls, data: Any) -> Any:
        """A RESULT.json: take its final scene (and its edge)."""
        if isinstance(data, dict) and "objects" not in data and "final_scene" in data:
            return {"edge": data.get("edge", 0.05), "objects": data["final_scene"]}
        return data


@dataclass(frozen=True)
class SceneFile:
    """A loaded scene: its edge (m), the world configured for it, and its blocks as BlockSpecs."""

    path: str
    edge: float
    world: WorldConfig
    blocks: tuple[BlockSpec, ...]

    @property
    def positions(self) -> dict[int, Vec3]:
        """Block centre per object id."""
        return {b.id: b.position for b in self.blocks}


def yaw_of(q: Quat) -> float:
    """The rotation about z of a quaternion (x, y, z, w)."""
    x, y, z, w = q
    return math.atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z))


def _tilt_deg(q: Quat) -> float:
    """How far the block's z axis leans from the world's z axis, in degrees."""
    x, y, _z, _w = q
    n = math.sqrt(sum(v * v for v in q)) or 1.0
    cos_tilt = 1.0 - 2.0 * (x * x + y * y) / (n * n)
    return math.degrees(math.acos(max(-1.0, min(1.0, cos_tilt))))


def parse_scene(data: Any, path: Path | str = "<scene>", base: WorldConfig = WorldConfig()) -> SceneFile:
    """Validate scene data (already read JSON); SceneFileError names the field that is wrong."""
    try:
        model = SceneFileModel.model_validate(data)
    except ValidationError as err:
        field, message = describe_error(err.errors(include_url=False)[0])
        raise SceneFileError(path, field, message) from None
    world = dataclasses.replace(base, edge=model.edge)
    e = model.edge
    seen: set[int] = set()
    blocks: list[BlockSpec] = []
    for i, o in enumerate(model.objects):
        where = f"objects.{i}"
        if o.id in seen:
            raise SceneFileError(path, f"{where}.id", f"id {o.id} appears twice")
        seen.add(o.id)
        try:
            check_block(o.color, o.shape)
        except ValueError as err:
            raise SceneFileError(path, where, str(err)) from None
        x, y, z = o.position
        if abs(x) > world.table_half_x - e / 2 + 1e-6 or abs(y) > world.table_half_y - e / 2 + 1e-6:
            raise SceneFileError(
                path,
                f"{where}.position",
                f"({x:.3f}, {y:.3f}) lies off the table (|x| <= {world.table_half_x - e / 2:.3f}, "
                f"|y| <= {world.table_half_y - e / 2:.3f})",
            )
        if z < e / 2 - 0.2 * e:
            raise SceneFileError(
                path, f"{where}.position", f"z = {z:.3f} is below the table top (at least {e / 2})"
            )
        quat: Quat = quat_of(o.orientation) if o.orientation is not None else (0.0, 0.0, 0.0, 1.0)
        if _tilt_deg(quat) > 10.0:
            raise SceneFileError(
                path, f"{where}.orientation", "the block is tipped over (only rotations about z)"
            )
        blocks.append(BlockSpec(o.id, o.color, o.shape, (float(x), float(y), float(z)), yaw_of(quat)))
    for a_i, a in enumerate(blocks):
        for b_i in range(a_i + 1, len(blocks)):
            b = blocks[b_i]
            gap = [abs(p - q) for p, q in zip(a.position, b.position)]
            if max(gap) < 0.9 * e:
                raise SceneFileError(
                    path,
                    f"objects.{b_i}.position",
                    f"block {b.id} overlaps block {a.id} (centres {math.dist(a.position, b.position):.3f} m apart)",
                )
    return SceneFile(str(path), e, world, tuple(blocks))


def load_scene_file(
    path: Path | str, base: WorldConfig = WorldConfig(), check_stands: bool = True
) -> SceneFile:
    """Read, validate and (by default) simulate a scene file: it must stand as given."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise SceneFileError(path, "", f"cannot read the file ({err.strerror or err})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise SceneFileError(path, "", f"not valid JSON: {err}") from None
    scene = parse_scene(data, path, base)
    if check_stands:
        moved = blocks_that_move(scene)
        if moved:
            shown = ", ".join(f"block {i} ({d * 1000:.0f} mm)" for i, d in moved[:5])
            raise SceneFileError(
                path, "objects", f"the scene does not stand as given: {shown} moved under gravity"
            )
    return scene


def blocks_that_move(scene: SceneFile, tolerance: float = 0.2) -> list[tuple[int, float]]:
    """Lay the scene in PyBullet, let it settle; (id, displacement m) of blocks that moved > tolerance·edge."""
    from spg.world.tabletop import TabletopEnv

    with TabletopEnv(scene.world) as env:
        env.reset(seed=0, blocks=scene.blocks)
        out = []
        for b in scene.blocks:
            d = math.dist(env.position(b.id), b.position)
            if d > tolerance * scene.edge:
                out.append((b.id, d))
    return out


def scene_to_json(edge: float, blocks: tuple[BlockSpec, ...] | list[BlockSpec]) -> dict[str, Any]:
    """The scene-file dict of some blocks (orientation from their yaw)."""
    return {
        "edge": edge,
        "objects": [
            {
                "id": b.id,
                "color": b.color,
                "shape": b.shape,
                "position": list(b.position),
                "orientation": [0.0, 0.0, math.sin(b.yaw / 2), math.cos(b.yaw / 2)],
            }
            for b in blocks
        ],
    }


def scene_json(scene: Scene) -> list[dict[str, Any]]:
    """A settled scene as RESULT.json writes it: every object's id, attributes, box and world pose."""
    return [
        {
            "id": o.id,
            "color": o.color,
            "shape": o.shape,
            "box": list(o.box.as_tuple()),
            "position": list(o.pose.position),
            "orientation": list(o.pose.orientation),
        }
        for o in scene.objects
    ]
