"""Hand routes for top-down pick and place: Cartesian waypoints, yaws, and block orientations.

A waypoint is (grasp-point position in m, hand yaw in rad, hand speed cap in m/s). The arm
turns its hand with its first joint, so routes across the table sweep around the base (`arc`)
and the hand's yaw is chosen relative to the arm's direction (`yaw_choices`).
"""

from __future__ import annotations

import math

import numpy as np

from spg.core.types import Vec3
from spg.world.bullet import import_pybullet

Waypoint = tuple[Vec3, float, float]


def wrap(a: float) -> float:
    """An angle (rad) wrapped into [-pi, pi)."""
    return (a + math.pi) % (2 * math.pi) - math.pi


def yaw_of(quat: tuple[float, ...] | np.ndarray) -> tuple[float, bool]:
    """A block's yaw (rad, from a horizontal body axis) and whether one body axis is vertical."""
    pb = import_pybullet()
    r = np.array(pb.getMatrixFromQuaternion(list(quat))).reshape(3, 3)
    vertical = int(np.argmax(np.abs(r[2, :])))
    upright = abs(r[2, vertical]) > 0.985
    axis = r[:, (vertical + 1) % 3]
    return math.atan2(axis[1], axis[0]), upright


def hand_yaw(quat: np.ndarray) -> float:
    """The yaw (rad) of a hand pointing down: the angle of its x axis in the table plane."""
    pb = import_pybullet()
    r = np.array(pb.getMatrixFromQuaternion(list(quat))).reshape(3, 3)
    return math.atan2(r[1, 0], r[0, 0])


def segment(a: Vec3, b: Vec3, yaw_a: float, yaw_b: float, speed: float) -> list[Waypoint]:
    """Waypoints every 4 cm on the straight line from a to b (m), the yaw turning evenly; speed in m/s."""
    n = max(1, int(math.ceil(math.dist(a, b) / 0.04)))
    d = wrap(yaw_b - yaw_a)
    out: list[Waypoint] = []
    for k in range(1, n + 1):
        f = k / n
        out.append(
            (
                (a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f, a[2] + (b[2] - a[2]) * f),
                yaw_a + d * f,
                speed,
            )
        )
    return out


def natural_yaw(base: tuple[float, float], p: Vec3 | np.ndarray) -> float:
    """The hand yaw (rad) the wrist is most at ease with over point `p`: the arm's direction from `base`."""
    return math.atan2(p[1] - base[1], p[0] - base[0])


def arc(
    base: tuple[float, float], base_yaw: float, a: Vec3, b: Vec3, yaw_a: float, yaw_b: float, speed: float
) -> list[Waypoint]:
    """Waypoints about every 4 cm from a to b around `base` (angle, radius, height and yaw evenly).

    The hand stays out of the base's column, as an arm sweeping its first joint does. Angles
    are taken from the arm's zero direction `base_yaw` and never wrapped, so the sweep stays off
    the blind spot behind the base; the hand's yaw relative to the arm's direction changes
    evenly (the wrist never winds up).
    """
    bx, by = base
    ra, rb = math.hypot(a[0] - bx, a[1] - by), math.hypot(b[0] - bx, b[1] - by)
    ta = base_yaw + wrap(math.atan2(a[1] - by, a[0] - bx) - base_yaw)
    tb = base_yaw + wrap(math.atan2(b[1] - by, b[0] - bx) - base_yaw)
    dt = tb - ta
    length = abs(dt) * max(ra, rb) + abs(rb - ra) + abs(b[2] - a[2])
    n = max(1, int(math.ceil(length / 0.04)))
    rel_a, rel_b = wrap(yaw_a - natural_yaw(base, a)), wrap(yaw_b - natural_yaw(base, b))
    out: list[Waypoint] = []
    for k in range(1, n + 1):
        f = k / n
        r, t = ra + (rb - ra) * f, ta + dt * f
        pos = (bx + r * math.cos(t), by + r * math.sin(t), a[2] + (b[2] - a[2]) * f)
        out.append((pos, t + rel_a + (rel_b - rel_a) * f, speed))
    return out


def yaw_choices(base: tuple[float, float], block_yaw: float, at: Vec3 | np.ndarray) -> list[float]:
    """Hand yaws block_yaw + k 90 deg over `at`, nearest to the natural one first, at most 100 deg from it."""
    nat = natural_yaw(base, at)
    out = [wrap(block_yaw + k * math.pi / 2) for k in range(4)]
    out = [y for y in out if abs(wrap(y - nat)) <= math.radians(100)]
    return sorted(out, key=lambda y: abs(wrap(y - nat)))


def hand_over(target: Vec3, yaw: float, local: tuple[float, float]) -> tuple[float, float]:
    """Where the grasp point goes (x, y in m) so that a block held `local` off-centre (hand frame) is over `target`."""
    return (
        target[0] - (math.cos(yaw) * local[0] - math.sin(yaw) * local[1]),
        target[1] - (math.sin(yaw) * local[0] + math.cos(yaw) * local[1]),
    )
