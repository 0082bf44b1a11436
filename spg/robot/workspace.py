"""Where the arm works: the ring of the table it reaches top-down, and scenes laid out inside it.

The Panda reaches about 0.75 m from its base; the table is 1.8 m x 1.3 m. It stands on the
table's centre and everything it handles (loose blocks and the structure) is laid out in the
ring `reach_inner`..`reach_outer` around it (but for the wedge behind the base that its first
joint cannot turn to), a `margin` inside (spg.world.episode.layout_for
takes the region).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from spg.robot.config import RobotConfig


@dataclass(frozen=True)
class ReachRing:
    """The table region an arm reaches: radii (m) around its base, `margin` (m) kept inside."""

    centre: tuple[float, float]
    inner: float
    outer: float
    blind_direction: float = math.pi / 2
    blind_half_angle: float = 0.0
    margin: float = 0.03

    def __call__(self, x: float, y: float) -> bool:
        """Whether a block centred at (x, y) lies in the ring (with the margin), off the blind wedge."""
        dx, dy = x - self.centre[0], y - self.centre[1]
        r = math.hypot(dx, dy)
        if not self.inner + self.margin <= r <= self.outer - self.margin:
            return False
        off = abs((math.atan2(dy, dx) - self.blind_direction + math.pi) % (2 * math.pi) - math.pi)
        return off * r >= self.blind_half_angle * r + self.margin


def reach_ring(config: RobotConfig) -> ReachRing:
    """The ring an arm with this configuration works in."""
    return ReachRing(
        config.base,
        config.reach_inner,
        config.reach_outer,
        config.base_yaw + math.pi,
        config.blind_half_angle,
    )
