"""Search behaviour: mismatch flagged, determinism, noise, plug-in policy and head mover, variants."""

from __future__ import annotations

import dataclasses

import pytest

from spg.core.types import Box, Direction, KeepAtHead, MoveHead, Vec3
from spg.plan import PlanConfig, SearchConfig, plan_demonstration
from spg.plan.instruction import sketch_instruction
from spg.plan.pruning import OraclePolicyStandIn
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

from .conftest import macros_of, rebuild_sims


def test_row_labelled_tower_is_flagged_not_explained(make_demo, concepts):
    demo = make_demo("row", 3, seed=4, instruction="build a tower of size 3 using red cubes")
    result = plan_demonstration(demo, {"tower": concepts["tower"]})
    assert not result.explained and result.suspect
    assert "may not match its instruction" in result.verdict
    assert result.best.placements_matched < 3 and result.best.reward < 2.0


def test_tower_labelled_tower_is_explained_by_its_call(make_demo, concepts):
    demo = make_demo("tower", 3, seed=4, instruction="build a tower of size 3 using red cubes")
    result = plan_demonstration(demo, {"tower": concepts["tower"]})
    assert result.explained and result.verdict == "explains all 3 placements as tower(3)"


def test_unexplainable_demo_gets_a_low_reward_verdict(make_demo, library):
    lib, table = library("staircase")
    demo = make_demo("staircase", 3, seed=1)
    last = demo.keyframes[-1]
    moved = [
        o
        for o in last.objects
        if o.id not in demo.keyframes[-2].ids or o.pose != demo.keyframes[-2].by_id(o.id).pose
    ]
    wrong = dataclasses.replace(moved[0].box, d=moved[0].box.d + 0.3)  # a wrong placement
    objs = tuple(dataclasses.replace(o, box=wrong) if o.id == moved[0].id else o for o in last.objects)
    bad = dataclasses.replace(
        demo, keyframes=demo.keyframes[:-1] + (dataclasses.replace(last, objects=objs),)
    )
    result = plan_demonstration(bad, lib, macros=table)
    assert not result.explained and result.verdict.startswith("explains 5 of 6 placements")


def test_dropped_keyframe_is_still_explained(make_demo, library):
    lib, table = library("staircase")
    demo = make_demo("staircase", 3, seed=2)
    frames = demo.keyframes[:2] + demo.keyframes[3:]  # S2 dropped: one step places two blocks
    result = plan_demonstration(dataclasses.replace(demo, keyframes=frames), lib, macros=table)
    assert result.explained and result.best.placements_expected == 6


def test_same_seed_same_plans(make_demo, library):
    lib, table = library("boundary")
    demo = make_demo("boundary", 4, seed=3)
    for variant in ("mcts+l+p", "mcts+l-p"):
        cfg = PlanConfig(variant=variant, seed=11, expansions=1500)
        a = plan_demonstration(demo, lib, cfg, macros=table)
        b = plan_demonstration(demo, lib, cfg, macros=table)
        assert a.plans == b.plans and a.expansions == b.expansions


def test_top_k_plans_are_distinct_ranked_and_valid(make_demo, library):
    lib, table = library("pyramid")
    demo = make_demo("pyramid", 3, seed=0)
    result = plan_demonstration(demo, lib, PlanConfig(k=5), macros=table)
    assert 1 < len(result.plans) <= 5
    assert len({p.actions for p in result.plans}) == len(result.plans)
    rewards = [p.reward for p in result.plans]
    assert rewards == sorted(rewards, reverse=True)
    for plan in result.plans:
        assert rebuild_sims(demo, lib, plan) is not None  # never a physically impossible placement
        assert isinstance(plan.actions[-1], KeepAtHead) or macros_of(plan)[-1:]  # no trailing moves


def test_library_beats_primitives_only_search_on_a_budget(make_demo, library):
    lib, table = library("boundary")
    demo = make_demo("boundary", 5, seed=5)
    with_lib = plan_demonstration(demo, lib, PlanConfig(expansions=2000), macros=table)
    greedy = plan_demonstration(demo, lib, PlanConfig(variant="mcts-l+p"), macros=table)
    assert with_lib.explained and macros_of(with_lib.best)
    assert macros_of(greedy.best) == [] and len(greedy.plans) == 1


def test_greedy_primitives_fail_on_a_staircase(make_demo, library):
    lib, table = library("staircase")
    result = plan_demonstration(
        make_demo("staircase", 4, seed=0), lib, PlanConfig(variant="mcts-l+p"), macros=table
    )
    assert not result.explained  # the policy cannot move down; only macros/stack could


class CountingPolicy:
    """A policy plug-in: delegates to the stand-in and counts calls."""

    name = "counting"

    def __init__(self) -> None:
        self.inner = OraclePolicyStandIn(Camera(WorldConfig().camera), 0.05)
        self.calls = 0

    def propose(self, head_box: Box, next_box: Box):
        self.calls += 1
        return self.inner.propose(head_box, next_box)


class WobblyMover:
    """A head-mover plug-in whose steps are a few mm off (like a neural action simulator)."""

    def move(self, head: Vec3, direction: Direction) -> Vec3:
        u = direction.unit
        return (head[0] + 0.053 * u[0] + 0.004, head[1] + 0.048 * u[1] - 0.003, head[2] + 0.051 * u[2])


def test_policy_and_head_mover_plug_in(make_demo, library):
    lib, table = library("staircase")
    demo = make_demo("staircase", 3, seed=1)
    policy = CountingPolicy()
    result = plan_demonstration(demo, lib, PlanConfig(policy=policy, head_mover=WobblyMover()), macros=table)
    assert policy.calls > 0 and result.explained
    assert macros_of(result.best) == [("tower", 1), ("tower", 2), ("tower", 3)]


def test_oracle_stand_in_proposals():
    cam, e = Camera(WorldConfig().camera), 0.05
    policy = OraclePolicyStandIn(cam, e)
    at = lambda x, y, z: cam.box_of_block((x, y, z), e)
    assert policy.propose(at(0, 0, 0.025), at(0, 0, 0.025)) == KeepAtHead()
    assert policy.propose(at(0, 0, 0.025), at(0.1, 0, 0.025)) == MoveHead(Direction.RIGHT)
    assert policy.propose(at(0, 0, 0.025), at(0, 0, 0.075)) == MoveHead(Direction.TOP)
    assert policy.propose(at(0, 0, 0.025), at(0, -0.05, 0.025)) == MoveHead(Direction.FRONT)
    assert policy.propose(at(0, 0, 0.025), at(0.05, -0.05, 0.025)) == MoveHead(
        Direction.RIGHT
    )  # tie: enum order


def test_instruction_reader():
    names = ["row", "tower", "staircase", "diagonal_45"]
    assert sketch_instruction("build a tower of size 3 using red cubes", names) == ("tower", 3)
    assert sketch_instruction("make a red staircase with five blocks", names) == ("staircase", 5)
    assert sketch_instruction("build a inverted row of size 3 using red cubes", names) is None
    assert sketch_instruction("build a diagonal 45 of size 4", names) == ("diagonal_45", 4)
    assert sketch_instruction("build a rewot of size 3", names) is None
    assert sketch_instruction("build a staircase made of 3 towers", ["tower"]) is None
    assert sketch_instruction("construct a tower of red cubes of size 4", names) == ("tower", 4)
    assert sketch_instruction("make a tower with 3 red cubes", names) == ("tower", 3)


def test_unknown_variant_is_rejected():
    with pytest.raises(ValueError, match="unknown search variant"):
        SearchConfig(variant="mcts")


def test_floating_blocks_are_never_planned(concepts):
    import numpy as np

    from spg.demos.synthetic import lattice_demo
    from spg.ground.demonstration import TaskSpec
    from spg.lang import parse_program

    hover = parse_program(
        "def hover(n, objects):\n    keep_at_head(objects)\n    move_head('right')\n"
        "    move_head('top')\n    keep_at_head(objects)\n"
    )[0]
    demo = lattice_demo(
        {**concepts, "hover": hover}, TaskSpec("hover", (1,), "red", "cube"), np.random.default_rng(0)
    )
    for variant in ("mcts+l+p", "mcts+l-p", "mcts-l+p"):
        result = plan_demonstration(demo, {}, PlanConfig(variant=variant, expansions=2000))
        assert not result.explained and result.verdict.startswith("explains 1 of 2 placements")
        assert rebuild_sims(demo, {}, result.best) is not None
