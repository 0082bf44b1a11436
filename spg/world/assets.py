"""Block visuals and shapes for PyBullet: plain cubes, dice with pips, lego bricks with studs.

All three types share one collision box (so they stack alike); they differ only in looks.
Textures and the textured cube mesh are generated deterministically into a cache folder.
"""

from __future__ import annotations

import hashlib
import io
import tempfile
from dataclasses import dataclass
from pathlib import Path
from types import MappingProxyType
from typing import Mapping

from PIL import Image, ImageDraw

from spg.core.files import write_bytes_atomic
from spg.world.config import RGBA, SHAPES

ASSET_VERSION = "1"
COLLISION_SHRINK = 0.96
"""Horizontal collision size as a fraction of the edge: a 2 mm play between neighbours.

Blocks set side by side on the lattice then never press on each other, which keeps Bullet's
solver stable and lets neighbouring columns rest (sleep) independently.
"""
_TEXTURE_PX = 64
_PIPS: Mapping[int, tuple[tuple[float, float], ...]] = MappingProxyType(
    {
        1: ((0.5, 0.5),),
        2: ((0.27, 0.27), (0.73, 0.73)),
        3: ((0.27, 0.27), (0.5, 0.5), (0.73, 0.73)),
        4: ((0.27, 0.27), (0.73, 0.27), (0.27, 0.73), (0.73, 0.73)),
        5: ((0.27, 0.27), (0.73, 0.27), (0.5, 0.5), (0.27, 0.73), (0.73, 0.73)),
        6: ((0.27, 0.25), (0.73, 0.25), (0.27, 0.5), (0.73, 0.5), (0.27, 0.75), (0.73, 0.75)),
    }
)
# Faces of the generated cube mesh: (normal, u axis, v axis, die value); opposite faces sum to 7.
_FACES = (
    ((0, 0, 1), (1, 0, 0), (0, 1, 0), 5),
    ((0, 0, -1), (1, 0, 0), (0, -1, 0), 2),
    ((1, 0, 0), (0, 1, 0), (0, 0, 1), 3),
    ((-1, 0, 0), (0, -1, 0), (0, 0, 1), 4),
    ((0, 1, 0), (-1, 0, 0), (0, 0, 1), 1),
    ((0, -1, 0), (1, 0, 0), (0, 0, 1), 6),
)


@dataclass(frozen=True)
class AssetFiles:
    """Paths of the generated block assets."""

    cube_mesh: Path
    cube_texture: Path
    dice_texture: Path


def default_cache_dir() -> Path:
    """Where generated assets live: a versioned folder under the system temp dir."""
    return Path(tempfile.gettempdir()) / f"spg-assets-v{ASSET_VERSION}"


def face_image(value: int | None, px: int = _TEXTURE_PX) -> Image.Image:
    """One white face with a thin grey border and, for dice, `value` black pips."""
    img = Image.new("RGB", (px, px), (255, 255, 255))
    draw = ImageDraw.Draw(img)
    border = max(1, px // 32)
    draw.rectangle([0, 0, px - 1, px - 1], outline=(150, 150, 150), width=border)
    if value is not None:
        r = px * 0.09
        for u, v in _PIPS[value]:
            draw.ellipse([u * px - r, v * px - r, u * px + r, v * px + r], fill=(20, 20, 20))
    return img


def atlas_image(dice: bool, px: int = _TEXTURE_PX) -> Image.Image:
    """A 3x2 texture atlas: face k (0..5 in _FACES order) in cell (k % 3, k // 3)."""
    atlas = Image.new("RGB", (3 * px, 2 * px), (255, 255, 255))
    for k, face in enumerate(_FACES):
        atlas.paste(face_image(face[3] if dice else None, px), ((k % 3) * px, (k // 3) * px))
    return atlas


def cube_mesh_text() -> str:
    """Wavefront OBJ of a unit cube whose faces map to the cells of the 3x2 atlas."""
    vs: list[str] = []
    vts: list[str] = []
    vns: list[str] = []
    fs: list[str] = []
    for k, (n, u, v, _) in enumerate(_FACES):
        u0, v0 = (k % 3) / 3.0, 1.0 - (k // 3 + 1) / 2.0
        for du, dv in ((0, 0), (1, 0), (1, 1), (0, 1)):
            p = [0.5 * n[i] + (du - 0.5) * u[i] + (dv - 0.5) * v[i] for i in range(3)]
            vs.append(f"v {p[0]:.6f} {p[1]:.6f} {p[2]:.6f}")
            vts.append(f"vt {u0 + du / 3.0:.6f} {v0 + dv / 2.0:.6f}")
        vns.append(f"vn {n[0]} {n[1]} {n[2]}")
        b, m = 4 * k, k + 1
        fs.append(f"f {b + 1}/{b + 1}/{m} {b + 2}/{b + 2}/{m} {b + 3}/{b + 3}/{m}")
        fs.append(f"f {b + 1}/{b + 1}/{m} {b + 3}/{b + 3}/{m} {b + 4}/{b + 4}/{m}")
    return "\n".join(["# SPG unit cube, one atlas cell per face", "o block", *vs, *vts, *vns, *fs]) + "\n"


def _write_atomic(path: Path, data: bytes) -> None:
    """Write bytes to path via a temp file and os.replace (safe under concurrent writers)."""
    write_bytes_atomic(path, data)


def _png_bytes(img: Image.Image) -> bytes:
    """PNG encoding of an image."""
    buf = io.BytesIO()
    img.save(buf, format="PNG")
    return buf.getvalue()


def ensure_assets(cache_dir: Path | None = None) -> AssetFiles:
    """Generate (once) the cube mesh and the cube/dice textures; return their paths."""
    folder = cache_dir or default_cache_dir()
    folder.mkdir(parents=True, exist_ok=True)
    payloads = {
        "block.obj": cube_mesh_text().encode(),
        "cube.png": _png_bytes(atlas_image(dice=False)),
        "dice.png": _png_bytes(atlas_image(dice=True)),
    }
    paths = {}
    for name, data in payloads.items():
        stem, ext = name.rsplit(".", 1)
        path = folder / f"{stem}-{hashlib.sha1(data).hexdigest()[:10]}.{ext}"
        if not path.exists():
            _write_atomic(path, data)
        paths[name] = path
    return AssetFiles(paths["block.obj"], paths["cube.png"], paths["dice.png"])


def rgba_of(color: str) -> tuple[float, float, float, float]:
    """RGBA of a colour name, with a clear error for unknown names."""
    try:
        return RGBA[color]
    except KeyError:
        raise ValueError(f"unknown block colour {color!r} (known: {', '.join(RGBA)})") from None


def check_block(color: str, shape: str) -> None:
    """Raise ValueError unless the colour and the shape are known."""
    rgba_of(color)
    if shape not in SHAPES:
        raise ValueError(f"unknown block shape {shape!r} (known: {', '.join(SHAPES)})")


def stud_offsets(edge: float) -> list[tuple[float, float, float]]:
    """Centres of a lego brick's four studs relative to the block centre."""
    q, h = edge / 4.0, edge / 2.0 + stud_height(edge) / 2.0
    return [(sx * q, sy * q, h) for sx in (-1, 1) for sy in (-1, 1)]


def stud_height(edge: float) -> float:
    """Height of a lego stud."""
    return 0.16 * edge


class BlockFactory:
    """Creates block bodies in one PyBullet client, caching shapes and textures per instance."""

    def __init__(self, client: int, edge: float, files: AssetFiles | None = None, mass: float = 0.1) -> None:
        from spg.world.bullet import import_pybullet

        pb = import_pybullet()

        self._pb = pb
        self.client = client
        self.edge = edge
        self.mass = mass
        self.files = files or ensure_assets()
        half = edge / 2.0
        self._collision = pb.createCollisionShape(
            pb.GEOM_BOX,
            halfExtents=[half * COLLISION_SHRINK, half * COLLISION_SHRINK, half],
            physicsClientId=client,
        )
        self._visuals: dict[tuple[str, str], int] = {}
        self._textures: dict[str, int] = {}

    def _texture(self, shape: str) -> int:
        """The client's texture id for a shape: pips for dice, bordered faces otherwise (loaded once)."""
        path = str(self.files.dice_texture if shape == "dice" else self.files.cube_texture)
        if path not in self._textures:
            self._textures[path] = self._pb.loadTexture(path, physicsClientId=self.client)
        return self._textures[path]

    def _visual(self, color: str, shape: str) -> int:
        """The visual shape id of a (colour, shape) block (created once)."""
        key = (color, shape)
        if key in self._visuals:
            return self._visuals[key]
        pb, e, rgba = self._pb, self.edge, list(rgba_of(color))
        if shape in ("cube", "dice"):
            vid = pb.createVisualShape(
                pb.GEOM_MESH,
                fileName=str(self.files.cube_mesh),
                meshScale=[e, e, e],
                rgbaColor=rgba,
                physicsClientId=self.client,
            )
        elif shape == "lego":
            offsets = stud_offsets(e)
            n = 1 + len(offsets)
            vid = pb.createVisualShapeArray(
                shapeTypes=[pb.GEOM_MESH] + [pb.GEOM_CYLINDER] * len(offsets),
                fileNames=[str(self.files.cube_mesh)] + [""] * len(offsets),
                meshScales=[[e, e, e]] + [[1.0, 1.0, 1.0]] * len(offsets),
                halfExtents=[[0.0] * 3] * n,
                radii=[0.0] + [0.14 * e] * len(offsets),
                lengths=[0.0] + [stud_height(e)] * len(offsets),
                rgbaColors=[rgba] * n,
                visualFramePositions=[[0.0, 0.0, 0.0]] + [list(o) for o in offsets],
                physicsClientId=self.client,
            )
        else:
            raise ValueError(f"unknown block shape {shape!r} (known: cube, dice, lego)")
        self._visuals[key] = vid
        return vid

    def create(
        self,
        color: str,
        shape: str,
        position: tuple[float, float, float],
        orientation: tuple[float, float, float, float],
        collide: bool = True,
    ) -> int:
        """A new block body at the given pose; returns its body id.

        `collide=False`: a static body that is only drawn (no mass, no collision shape), e.g. to
        render what the scene would look like with another block in a block's place.
        """
        pb = self._pb
        body = pb.createMultiBody(
            self.mass if collide else 0.0,
            self._collision if collide else -1,
            self._visual(color, shape),
            list(position),
            list(orientation),
            physicsClientId=self.client,
        )
        pb.changeVisualShape(
            body,
            -1,
            textureUniqueId=self._texture(shape),
            rgbaColor=list(rgba_of(color)),
            physicsClientId=self.client,
        )
        return body
