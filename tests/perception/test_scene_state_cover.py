"""A block another rests on (its top hidden: a cube and a lego brick look alike) in the agent's state:
kept for a named shape it may be, read again once uncovered, and a plan over it planned again."""

from __future__ import annotations

from spg.agent.perceived_run import misread_blocks
from spg.core.types import BlockSpec
from spg.goal.types import Goal, Slot
from spg.perception.scene_state import PerceivedBlock, track, with_cover

E = 0.05
COLORS = (("red", 0.99), ("green", 0.01))
SPLIT = (("cube", 0.499), ("dice", 0.01), ("lego", 0.5))  # what the network says of a covered cube
LEGO = (("cube", 0.004), ("dice", 0.001), ("lego", 0.99))
CUBE = (("cube", 0.99), ("dice", 0.001), ("lego", 0.004))
DIE = (("cube", 0.01), ("dice", 0.99), ("lego", 0.001))


def _block(
    i: int,
    at: tuple[float, float, float],
    shape: tuple[tuple[str, float], ...] = SPLIT,
    votes: int = 30,
    covered: bool = False,
) -> PerceivedBlock:
    return PerceivedBlock(i, at, 0.0, COLORS, shape, votes, True, frozenset({"red", "cube"}), covered)


def test_the_blocks_under_others_are_covered_and_the_top_and_loose_ones_are_not() -> None:
    stack = [_block(0, (0, 0, E / 2)), _block(1, (0, 0, 1.5 * E)), _block(2, (0, 0, 2.5 * E))]
    beside = _block(3, (1.02 * E, 0, E / 2))  # touching the tower's side, nothing on it
    marked = with_cover([*stack, beside], E)
    assert [b.covered for b in marked] == [True, True, False, False]


def test_a_covered_split_block_is_of_the_named_shape_and_an_uncovered_one_is_not() -> None:
    assert _block(0, (0, 0, E / 2), covered=True).shape == "cube"
    # the same probabilities with the top in view: the pixels showed no studs and no top of a cube
    assert _block(0, (0, 0, E / 2), covered=False).shape == "lego"
    # covered, but its pixels rule a cube out (pips on its sides)
    assert _block(0, (0, 0, E / 2), shape=DIE, covered=True).shape == "dice"


def test_a_covered_block_is_read_again_once_uncovered_even_from_fewer_pixels() -> None:
    state = (_block(0, (0, 0, E / 2), votes=28, covered=True),)
    uncovered = (_block(0, (0, 0, E / 2), shape=LEGO, votes=20, covered=False),)
    now = track(state, uncovered, E)[0]
    assert now.shape == "lego" and not now.covered and now.votes == 28


def test_a_block_seen_loose_keeps_that_reading_when_built_on() -> None:
    state = (_block(0, (0, 0, E / 2), shape=CUBE, votes=20, covered=False),)
    built_on = (_block(0, (0, 0, E / 2), shape=SPLIT, votes=77, covered=True),)
    now = track(state, built_on, E)[0]
    assert now.p_shape == CUBE and not now.covered
    # between two loose readings the one with more pixels speaks (colour and shape)
    more = (_block(0, (0, 0, E / 2), shape=LEGO, votes=77, covered=False),)
    assert track(state, more, E)[0].p_shape == LEGO


def test_an_assigned_block_read_again_as_another_kind_is_misread() -> None:
    goal = Goal((Slot(0, (0, 0, 0), "red", "cube"), Slot(1, (0, 0, 1), "red", "cube")))
    blocks = (
        BlockSpec(3, "red", "lego", (0.0, 0.0, E / 2)),  # was taken for a cube while covered
        BlockSpec(5, "red", "cube", (0.0, 0.0, 1.5 * E)),
    )
    assert misread_blocks(((0, 3), (1, 5)), goal, blocks) == (3,)
    assert misread_blocks(((0, 5),), goal, blocks) == ()
