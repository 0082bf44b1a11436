"""Configuration of the simulated arm: where it stands, how far it reaches, how it moves and grips."""

from __future__ import annotations

import math
from dataclasses import dataclass

HOME: tuple[float, ...] = (0.0, -0.5, 0.0, -2.3, 0.0, 1.8, math.pi / 4)
"""The Panda's joint angles (rad) when it waits: arm folded above its base, hand down."""


@dataclass(frozen=True)
class RobotConfig:
    """How the Panda is mounted and how it moves.

    The Panda reaches about 0.8 m; the table is 1.8 m x 1.3 m, so it stands on the table's centre
    and works in the ring `reach_inner`..`reach_outer` around its base (scenes are laid out
    there when the arm builds, spg.robot.workspace).

    Parameters: `base` (x, y) of the base on the table top (m); `base_yaw` (rad) the direction
    the arm faces with its first joint at 0 (towards the camera: the joint's +-170 deg range
    leaves a blind wedge behind the base, `blind_half_angle` rad either side of straight back,
    where nothing is laid out); `home` where the hand waits, (dx, dy) from the base and height (m);
    `reach_inner`, `reach_outer` horizontal radii (m) of the ring the hand reaches top-down at
    table height; `max_hand_height` highest grasp point (m above the table) it reaches;
    `approach` height (m) above a block's top at which the hand stops before going straight
    down; `clearance` (m) kept above everything standing when carrying a block across;
    `grasp_depth` (m) of the grasp point below a block's top; `release_gap` (m) above its
    target at which a block is let go; `finger_open` opening of each finger (m, at most 0.04);
    `finger_force` (N) per finger (gentle: squeezing harder makes a block pinched between the
    small pads turn in the grip; 6 N holds a 0.1 kg block with a wide margin);
    `finger_friction` Coulomb coefficient of the finger pads;
    `joint_speed` (rad/s) and `hand_speed` (m/s) limits; `slow_speed` (m/s) for the last
    centimetres down and up; `check_margin` (m) between the arm and any block not being
    handled that the collision check demands; `grip_shift` (m) how far off-centre, along the
    hand's thin side, the fingers may hold a block when the hand centred on it would not fit
    beside a taller neighbour of its target (the 7 cm hand is wider than a 5 cm block; the 2.8 cm
    finger pads stay on the block's face up to about 1 cm).
    """

    base: tuple[float, float] = (0.0, 0.0)
    base_yaw: float = -math.pi / 2
    home: tuple[float, float, float] = (0.3, 0.25, 0.35)
    blind_half_angle: float = math.radians(16)
    reach_inner: float = 0.27
    reach_outer: float = 0.74
    max_hand_height: float = 0.62
    approach: float = 0.06
    clearance: float = 0.04
    grasp_depth: float = 0.022
    release_gap: float = 0.002
    finger_open: float = 0.03
    finger_force: float = 6.0
    finger_friction: float = 1.5
    joint_speed: float = 2.0
    hand_speed: float = 0.6
    slow_speed: float = 0.2
    check_margin: float = 0.002
    grip_shift: float = 0.010
