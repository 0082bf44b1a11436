"""The slot solver's decisions (spg.agent.solver), each shown a case where getting it wrong changes the answer.

- neighbour pairs follow the offset's sign on every axis (cells away from the origin);
- "every block has a different colour" over kinds that differ in colour and shape: a scene with
  exactly three colours must be solved (each colour once), one with two must be refused;
- the refusals' words: what is short, by how much, the supply, and which constraints; only
  constraints that demand a number of a kind say "needs" (not "at most", not a position).
"""

from __future__ import annotations

import dataclasses
import time

import pytest

from spg.agent.constraints import (
    AllDifferent,
    Alternating,
    BaseWidth,
    CountOf,
    Kind,
    Near,
    NeighbourImplies,
    Only,
    Position,
)
from spg.agent.find_size import SceneBlock
from spg.agent.slots import Slot, concept_slots
from spg.agent.solver import neighbour_pairs, solve
from spg.core.errors import CannotBeDoneError

EDGE = 0.05


def blocks(*spec: tuple[str, str, int]) -> list[SceneBlock]:
    """(colour, shape, how many) -> scene blocks with ids in that order."""
    out: list[SceneBlock] = []
    for colour, shape, n in spec:
        out += [SceneBlock(len(out) + i, colour, shape, (0.0, 0.0, 0.0)) for i in range(n)]
    return out


def tower(concepts, n: int) -> tuple[Slot, ...]:
    return concept_slots(concepts, "tower", (n,), EDGE)


def refusal(slots, constraints, candidates) -> str:
    with pytest.raises(CannotBeDoneError) as err:
        solve(slots, constraints, candidates, "a tower")
    return str(err.value)


def test_neighbour_pairs_follow_the_offset_on_every_axis():
    # a 2 x 2 x 2 block of cells away from the origin, in an order unlike the cells'
    cells = [(x, y, z) for z in (3, 4) for y in (-2, -1) for x in (1, 2)]
    slots = [Slot(i, c) for i, c in enumerate(cells)]
    where = {c: i for i, c in enumerate(cells)}
    for offset in [(1, 0, 0), (0, 1, 0), (0, 0, 1), (-1, 0, 0), (0, 0, -1)]:
        got = neighbour_pairs(slots, offset)
        want = [
            (where[c], where[(c[0] + offset[0], c[1] + offset[1], c[2] + offset[2])])
            for c in cells
            if (c[0] + offset[0], c[1] + offset[1], c[2] + offset[2]) in where
        ]
        assert got == want and len(got) == 4, offset
    assert neighbour_pairs(slots, (2, 0, 0)) == []


def test_a_rule_about_the_block_below_binds_in_its_direction(concepts):
    # "every block on top of a red block is blue" with a red bottom block: the second block must
    # be blue; read upside down (the block below a red one is blue) green would do
    slots = tower(concepts, 3)
    rules = [NeighbourImplies("top", Kind("red"), Kind("blue")), Position("bottom", Kind("red"))]
    got = solve(slots, rules, blocks(("red", "cube", 1), ("green", "cube", 5), ("blue", "cube", 1)), "t")
    assert got.kinds[:2] == (("red", "cube"), ("blue", "cube"))
    msg = refusal(slots, rules, blocks(("red", "cube", 1), ("green", "cube", 5)))
    assert msg == (
        'unsatisfiable: these constraints conflict for a tower: "every block on top of a red block is blue" '
        'and "every block of the bottom layer is a red block"'
    )


def test_all_different_colours_over_kinds_of_two_attributes(concepts):
    slots = tower(concepts, 3)
    # a constraint on the shape too: the kinds are (colour, shape) pairs, four kinds, three
    # colours; each colour must appear once
    rules = [AllDifferent("color"), CountOf("at least", 1, Kind(None, "cube"))]
    three = blocks(("red", "cube", 1), ("red", "dice", 1), ("blue", "cube", 1), ("green", "cube", 1))
    got = solve(slots, rules, three, "a tower")
    assert sorted(c for c, _ in got.kinds) == ["blue", "green", "red"]
    assert len(set(got.block_ids)) == 3
    # three kinds, two colours: three different colours cannot be had (three different kinds can)
    two = blocks(("red", "cube", 2), ("red", "dice", 2), ("blue", "cube", 2))
    msg = refusal(slots, rules, two)
    assert msg == 'unsatisfiable: these constraints conflict for a tower: "every block has a different color"'
    # one colour only: no two blocks differ
    one = blocks(("red", "cube", 2), ("red", "dice", 2))
    assert refusal(slots, [AllDifferent("color")], one) == msg


def test_not_enough_blocks_names_the_supply(concepts):
    assert refusal(tower(concepts, 1), [], []) == (
        "not enough blocks: a tower needs 1 block, the scene has 0 that can be used (none)"
    )
    assert refusal(tower(concepts, 6), [], blocks(("blue", "dice", 2), ("red", "cube", 3))) == (
        "not enough blocks: a tower needs 6 blocks, the scene has 5 that can be used (3 red cubes, 2 blue dice)"
    )


def test_counts_of_blocks_take_the_plural_when_not_one(concepts):
    # the old text said "3 red cube" and "needs 1 blocks"
    msg = refusal(tower(concepts, 6), [], blocks(("red", "cube", 3), ("blue", "dice", 1), ("red", "lego", 1)))
    assert msg.endswith("(3 red cubes, 1 blue die, 1 red lego)")
    one = refusal(tower(concepts, 5), [Only(Kind("red"))], blocks(("red", "cube", 1), ("blue", "cube", 4)))
    assert "needs 5 red blocks, the scene has 1" in one
    assert one.endswith(": 4 blue cubes, 1 red cube")
    assert refusal(tower(concepts, 1), [], []).startswith(
        "not enough blocks: a tower needs 1 block, the scene"
    )


def test_a_shortage_of_a_kind_says_what_is_needed(concepts):
    lego = refusal(
        tower(concepts, 4), [Only(Kind(None, "lego"))], blocks(("red", "lego", 2), ("red", "cube", 3))
    )
    assert lego == (
        'not enough blocks: a tower with "every block is a lego" cannot be built from the blocks available '
        "(needs 4 lego, the scene has 2): 3 red cubes, 2 red lego"
    )
    alternating = Alternating("color", (Kind("red"), Kind("blue")))
    alt = refusal(tower(concepts, 5), [alternating], blocks(("red", "cube", 1), ("blue", "cube", 5)))
    assert alt == (
        'not enough blocks: a tower with "the blocks alternate between red and blue blocks (in build order)" '
        "cannot be built from the blocks available (needs at least 2 red blocks, 2 blue blocks, "
        "the scene has 1 red block, 5 blue blocks): 5 blue cubes, 1 red cube"
    )


def test_two_counts_short_together_are_both_named(concepts):
    # three red and three cubes: only one red cube, though each count alone could be met
    counts = [CountOf("at least", 3, Kind("red")), CountOf("at least", 3, Kind(None, "cube"))]
    msg = refusal(
        tower(concepts, 3), counts, blocks(("red", "dice", 3), ("blue", "cube", 3), ("red", "cube", 1))
    )
    assert msg == (
        'not enough blocks: a tower with "at least three blocks are red" and "at least three blocks are cubes" '
        "cannot be built from the blocks available "
        "(needs 3 red blocks, the scene has 4; needs 3 cubes, the scene has 4): 3 red dice, 3 blue cubes, 1 red cube"
    )
    exactly = refusal(
        tower(concepts, 3),
        [CountOf("exactly", 2, Kind("white", "lego"))],
        blocks(("white", "lego", 1), ("red", "cube", 5)),
    )
    assert "(needs 2 white lego, the scene has 1)" in exactly


def test_only_counts_that_demand_blocks_say_needs(concepts):
    # "at most none blue" and positions demand no number of blocks: no "needs" in their refusals
    at_most = refusal(
        tower(concepts, 3),
        [CountOf("at most", 0, Kind("blue"))],
        blocks(("red", "cube", 2), ("blue", "cube", 1)),
    )
    assert at_most == (
        'not enough blocks: a tower with "at most 0 blocks are blue" cannot be built from the blocks available: '
        "2 red cubes, 1 blue cube"
    )
    places = [Position("bottom", Kind("white")), Position("top", Kind("white"))]
    both = refusal(tower(concepts, 3), places, blocks(("white", "cube", 1), ("red", "cube", 2)))
    assert both == (
        'not enough blocks: a tower with "every block of the bottom layer is a white block" and '
        '"every block of the top layer is a white block" cannot be built from the blocks available: '
        "2 red cubes, 1 white cube"
    )


def test_alternation_without_values_binds_every_consecutive_pair(concepts):
    # a blue bottom block, then red, then blue again: two blue blocks needed, one there
    slots = tower(concepts, 3)
    rules = [Alternating("color"), Position("bottom", Kind("blue"))]
    msg = refusal(slots, rules, blocks(("red", "cube", 2), ("blue", "cube", 1)))
    assert msg.startswith("not enough blocks: a tower with ")
    got = solve(slots, rules, blocks(("red", "cube", 2), ("blue", "cube", 2)), "t")
    assert [c for c, _ in got.kinds] == ["blue", "red", "blue"]


def test_alternations_start_where_each_one_must(concepts):
    # colours red/blue and shapes cube/dice alternate; only red dice and blue cubes exist, so a
    # red start means a dice start: the two alternations need phases of their own
    slots = tower(concepts, 4)
    rules = [
        Alternating("color", (Kind("red"), Kind("blue"))),
        Alternating("shape", (Kind(None, "cube"), Kind(None, "dice"))),
        Position("bottom", Kind("red")),
    ]
    got = solve(slots, rules, blocks(("red", "dice", 2), ("blue", "cube", 2)), "t")
    assert got.kinds == (("red", "dice"), ("blue", "cube")) * 2
    # either phase may be the first value's
    first = solve(
        slots,
        rules[:1] + [Position("bottom", Kind("blue"))],
        blocks(("red", "dice", 2), ("blue", "cube", 2)),
        "t",
    )
    assert [c for c, _ in first.kinds] == ["blue", "red", "blue", "red"]


def test_base_width_binds(concepts):
    pyramid = concept_slots(concepts, "pyramid", (2,), EDGE)
    reds = blocks(("red", "cube", 6))
    assert len(solve(pyramid, [BaseWidth(3)], reds, "a pyramid").block_ids) == 4
    with pytest.raises(CannotBeDoneError, match='unsatisfiable: .*"'):
        solve(pyramid, [BaseWidth(5)], reds, "a pyramid")


def test_all_different_over_two_blocks_of_one_colour_is_refused(concepts):
    msg = refusal(tower(concepts, 2), [AllDifferent("color")], blocks(("red", "cube", 3)))
    assert msg == 'unsatisfiable: these constraints conflict for a tower: "every block has a different color"'
    assert solve(tower(concepts, 1), [AllDifferent("color")], blocks(("red", "cube", 3)), "t").block_ids == (
        0,
    )


def test_near_with_no_neighbour_cannot_hold(concepts):
    # a one-block tower: a red block there has no blue block beside it
    near = [Near(Kind("red"), (Kind("blue"),)), Only(Kind("red"))]
    msg = refusal(tower(concepts, 1), near, blocks(("red", "cube", 2), ("blue", "cube", 2)))
    assert msg.startswith("unsatisfiable: these constraints conflict for a tower: ")


def test_a_shape_rule_with_colours_that_tell_the_kinds_apart(concepts):
    # the colours alone tell the three kinds apart; the shapes (two values) still need their own
    # encoding for "different shapes"
    got = solve(
        tower(concepts, 2),
        [AllDifferent("shape"), Position("bottom", Kind("red"))],
        blocks(("red", "cube", 1), ("blue", "cube", 1), ("green", "dice", 1)),
        "t",
    )
    assert got.kinds == (("red", "cube"), ("green", "dice"))


def test_blocks_of_a_kind_no_constraint_tells_apart_are_taken_in_id_order(concepts):
    # no constraint mentions the shape: dice 0, 1 and cubes 2, 3 are one kind, taken from id 0
    got = solve(tower(concepts, 2), [], blocks(("red", "dice", 2), ("red", "cube", 2)), "t")
    assert got.block_ids == (0, 1) and got.kinds == (("red", "dice"), ("red", "dice"))
    # no constraint mentions the colour: red 0, 1 before blue 2, 3
    got = solve(
        tower(concepts, 2), [Only(Kind(None, "cube"))], blocks(("red", "cube", 2), ("blue", "cube", 2)), "t"
    )
    assert got.block_ids == (0, 1)


def test_the_solution_times_the_solve(concepts):
    before = time.perf_counter()
    got = solve(
        tower(concepts, 3),
        [AllDifferent("color")],
        blocks(("red", "cube", 1), ("blue", "cube", 1), ("green", "cube", 1)),
        "t",
    )
    took = time.perf_counter() - before
    assert 0 < got.seconds <= took


def test_a_constraint_without_an_encoding_is_a_type_error(concepts):
    @dataclasses.dataclass(frozen=True)
    class Unknown:
        kind: str = "unknown"

        def text(self) -> str:
            return "unknown"

    with pytest.raises(TypeError, match=r"^no encoding for .*Unknown"):
        solve(tower(concepts, 1), [Unknown()], blocks(("red", "cube", 1)), "t")  # type: ignore[list-item]
