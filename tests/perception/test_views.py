"""A second camera view: a block hidden behind a tower from the front is seen from behind, and fused."""

from __future__ import annotations

import math

from spg.core.types import BlockSpec
from spg.perception.scene_state import observe
from spg.perception.views import fuse, views
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

E = WorldConfig().edge


def test_fuse_merges_what_both_views_see_and_adds_what_one_sees() -> None:
    from dataclasses import dataclass

    @dataclass(frozen=True)
    class Seen:
        position: tuple[float, float, float]
        votes: int

    front = [Seen((0.0, 0.0, E / 2), 30), Seen((0.2, 0.0, E / 2), 5)]
    back = [Seen((0.2 + 0.004, 0.0, E / 2), 40), Seen((0.0, 0.3, E / 2), 12)]
    fused = fuse([front, back], E)
    assert [b.votes for b in fused] == [30, 40, 12]  # the better view describes a block seen by both
    assert fuse([front, []], E) == front


def test_a_block_behind_a_tower_is_found_with_the_second_view(tiny_grounder) -> None:
    model, _ = tiny_grounder
    tower = [BlockSpec(i, "red", "dice", (0.0, -0.1, E / 2 + i * E)) for i in range(5)]
    hidden = BlockSpec(9, "blue", "dice", (0.0, -0.1 + 1.5 * E, E / 2))
    with TabletopEnv(WorldConfig()) as env:
        env.reset(0, [*tower, hidden])
        one = observe(env, model)
        two = observe(env, model, cameras=views(2))
    near = [b for b in two if math.dist(b.position, hidden.position) < E / 2]
    assert not [b for b in one if math.dist(b.position, hidden.position) < E / 2]
    assert len(near) == 1 and near[0].color == "blue"
    assert len(two) == len(one) + 1


def test_result_lists_the_blocks_it_cannot_read(tiny_grounder) -> None:
    from spg.perception.acting import PerceivedWorld

    model, _ = tiny_grounder
    tower = [BlockSpec(i, "red", "dice", (0.0, -0.1, E / 2 + i * E)) for i in range(2)]
    behind = [BlockSpec(5 + i, "green", "dice", (0.0, -0.1 + E, E / 2 + i * E)) for i in range(3)]
    with TabletopEnv(WorldConfig()) as env:
        env.reset(0, [*tower, *behind])
        world = PerceivedWorld(env, model)
        world.look()
    hidden = world.extra_json()["perceived_hidden"]
    inferred = [b for b in world.initial if b.id in hidden["inferred_under_others"]]
    assert inferred and all(b.votes == 0 for b in inferred)
    assert hidden["not_seen_last"] == []


def test_a_robot_filters_its_own_body_out_of_the_image(tiny_grounder, monkeypatch) -> None:
    from spg.robot.registry import make_robot

    model, _ = tiny_grounder
    bot = make_robot("panda")
    block = BlockSpec(0, "red", "dice", (0.1, -0.4, E / 2))
    with TabletopEnv(WorldConfig(), placer=bot.placer) as env:
        env.reset(0, [block])
        seen = observe(env, model)
        monkeypatch.setattr(type(bot.placer), "own_bodies", lambda self: ())
        unfiltered = observe(env, model)
    assert len(seen) == 1 and math.dist(seen[0].position, block.position) < E / 4
    assert len(unfiltered) > 1  # the arm's links and base read as blocks when not filtered out
