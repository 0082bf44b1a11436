"""Goals from executing a concept's program on the lattice."""

import pytest

from spg.core.errors import BadInputError
from spg.goal import goal_from_call

E = 0.05


def test_staircase_slots_ask_for_the_filter(concepts):
    g = goal_from_call(concepts, "staircase(3, filter('magenta', 'dice'))", E)
    assert [s.cell for s in g.slots] == [(0, 0, 0), (1, 0, 0), (1, 0, 1), (2, 0, 0), (2, 0, 1), (2, 0, 2)]
    assert {(s.color, s.shape) for s in g.slots} == {("magenta", "dice")}
    assert g.anchor is None and g.slots[0].wanted == "magenta dice"


def test_any_shape_and_anchor(concepts):
    g = goal_from_call(concepts, "pyramid(2, filter('red', 'any'))", E, anchor=(0.1, 0.0, 0.025))
    assert len(g.slots) == 4 and g.slots[3].cell == (1, 0, 1)
    assert g.slots[0].accepts("red", "lego") and not g.slots[0].accepts("blue", "lego")
    assert g.anchor == (0.1, 0.0, 0.025)


def test_bad_call_is_a_clear_error(concepts):
    with pytest.raises(BadInputError, match="cannot read the call"):
        goal_from_call(concepts, "tower(3, filter('red'", E)
    with pytest.raises(BadInputError, match="unknown concept|cannot read"):
        goal_from_call(concepts, "rewot(3, filter('red', 'cube'))", E)
