"""World configuration: block edge, table extent, camera. Passed explicitly, never global."""

from __future__ import annotations

from dataclasses import dataclass

COLORS: tuple[str, ...] = (
    "red",
    "green",
    "blue",
    "yellow",
    "cyan",
    "magenta",
    "white",
    "orange",
    "purple",
    "gray",
)
HELD_OUT_COLORS: tuple[str, ...] = ("chocolate",)
SHAPES: tuple[str, ...] = ("cube", "dice", "lego")


def block_noun(shape: str | None, plural: bool = False) -> str:
    """The noun for blocks of a shape word: "cube"/"cubes", "die"/"dice", "lego"/"lego"; None: "block"/"blocks".

    A shape word learned later gets an "s" in the plural ("prism" -> "prisms").
    """
    noun = shape or "block"
    if plural:
        return {"dice": "dice", "die": "dice", "lego": "lego"}.get(noun, noun + "s")
    return "die" if noun == "dice" else noun


RGBA: dict[str, tuple[float, float, float, float]] = {
    "red": (0.85, 0.12, 0.12, 1.0),
    "green": (0.15, 0.70, 0.20, 1.0),
    "blue": (0.15, 0.30, 0.90, 1.0),
    "yellow": (0.95, 0.85, 0.15, 1.0),
    "cyan": (0.15, 0.85, 0.90, 1.0),
    "magenta": (0.90, 0.20, 0.80, 1.0),
    "white": (0.95, 0.95, 0.95, 1.0),
    "orange": (0.98, 0.55, 0.10, 1.0),
    "purple": (0.50, 0.20, 0.65, 1.0),
    "gray": (0.50, 0.50, 0.50, 1.0),
    "chocolate": (0.48, 0.25, 0.10, 1.0),
}


@dataclass(frozen=True)
class CameraConfig:
    """A fixed pinhole RGB-D camera (PyBullet view/projection conventions)."""

    eye: tuple[float, float, float] = (0.0, -1.5, 1.35)
    target: tuple[float, float, float] = (0.0, 0.03, 0.0)
    up: tuple[float, float, float] = (0.0, 0.0, 1.0)
    fov_deg: float = 54.0
    width: int = 320
    height: int = 240
    near: float = 0.05
    far: float = 5.0


@dataclass(frozen=True)
class WorldConfig:
    """Geometry of the tabletop: block edge (m), table half-extents (m), camera."""

    edge: float = 0.05
    table_half_x: float = 0.9
    table_half_y: float = 0.65
    camera: CameraConfig = CameraConfig()
    settle_steps: int = 240
    time_step: float = 1.0 / 240.0

    @property
    def block_z(self) -> float:
        """Height of the centre of a block resting on the table (table top at z=0)."""
        return self.edge / 2.0
