"""docs/extending.md, "A robot": a robot registered in ROBOTS (here one that teleports but reaches
only a disc around the table's centre) is laid out for, built with, and run by the robots
registry's own test, unchanged."""

from __future__ import annotations

from spg.robot.pick_place import FrameHook
from spg.robot.registry import ROBOTS, Robot, check_robot
from tests.robot import test_registry_robots as robots_test

REACH_M = 0.35


def disc_robot(on_frame: FrameHook | None, on_step: FrameHook | None) -> Robot:
    """Teleports like the default, within REACH_M of the table's centre."""
    placer = ROBOTS.get("teleport")(on_frame, on_step).placer
    return Robot("disc", placer, lambda x, y: x * x + y * y < REACH_M**2)


def test_a_registered_robot_is_chosen_by_name_and_runs_the_registry_test(monkeypatch):
    monkeypatch.setitem(ROBOTS._items, "disc", disc_robot)
    assert check_robot("disc") == "disc" and "disc" in ROBOTS.names()
    robots_test.test_every_robot_builds_a_small_tower("disc")
