"""Where the arm works: the ring of the table it reaches top-down, and scenes laid out inside it.

The Panda reaches about 0.75 m from its base; the table is 1.8 m x 1.3 m. It stands on the
table's centre and everything it handles (loose blocks and the structure) is laid out in the
ring `reach_inner`..`reach_outer` around it (but for the wedge behind the base that its first
joint cannot turn to), a `margin` inside (spg.demos.episode.layout_for
takes the region).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

from spg.core.types import Vec3
from spg.robot.config import RobotConfig


@dataclass(frozen=True)
class ReachRing:
    """The table region an arm reaches: radii (m) around its base, `margin` (m) kept inside.

    `blind_direction`, `blind_half_angle` (rad) the wedge behind the base it cannot turn to.
    Reaching down to a block, the arm's forearm and wrist (about 10 cm either side of the line
    from the base) pass over the `shadow_depth` m before it: a structure standing there higher
    than `shadow_height` m (block centres) is in the way (`around`).
    """

    centre: tuple[float, float]
    inner: float
    outer: float
    blind_direction: float = math.pi / 2
    blind_half_angle: float = 0.0
    margin: float = 0.03
    shadow_depth: float = 0.35
    shadow_half_width: float = 0.12
    shadow_height: float = 0.1

    def __call__(self, x: float, y: float) -> bool:
        """Whether a block centred at (x, y) lies in the ring (with the margin), off the blind wedge."""
        dx, dy = x - self.centre[0], y - self.centre[1]
        r = math.hypot(dx, dy)
        if not self.inner + self.margin <= r <= self.outer - self.margin:
            return False
        off = abs((math.atan2(dy, dx) - self.blind_direction + math.pi) % (2 * math.pi) - math.pi)
        return off * r >= self.blind_half_angle * r + self.margin

    def around(self, structure: Sequence[Vec3]) -> ClearOf:
        """Where a loose block may lie once `structure` (block centres, m) stands: in the ring and
        out of the structure's shadow (spg.demos.episode.ArmWorkspace)."""
        return ClearOf(self, tuple((p[0], p[1]) for p in structure if p[2] > self.shadow_height))

    def shadowed(self, x: float, y: float, tall: Sequence[tuple[float, float]]) -> bool:
        """Whether reaching (x, y) the arm would pass over one of the `tall` block centres (x, y in m)."""
        dx, dy = x - self.centre[0], y - self.centre[1]
        r = math.hypot(dx, dy)
        if r == 0.0:
            return False
        ux, uy = dx / r, dy / r
        for px, py in tall:
            qx, qy = px - self.centre[0], py - self.centre[1]
            along = qx * ux + qy * uy
            if r - self.shadow_depth <= along < r and abs(qx * uy - qy * ux) < self.shadow_half_width:
                return True
        return False


@dataclass(frozen=True)
class ClearOf:
    """A ring narrowed for loose blocks: off the shadow of the `tall` structure blocks (x, y in m)."""

    ring: ReachRing
    tall: tuple[tuple[float, float], ...]

    def __call__(self, x: float, y: float) -> bool:
        """In the ring and not behind a tall part of the structure, as seen from the base."""
        return self.ring(x, y) and not self.ring.shadowed(x, y, self.tall)


def reach_ring(config: RobotConfig) -> ReachRing:
    """The ring an arm with this configuration works in."""
    return ReachRing(
        config.base,
        config.reach_inner,
        config.reach_outer,
        config.base_yaw + math.pi,
        config.blind_half_angle,
    )
