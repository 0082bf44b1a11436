"""`spg do`'s independent checker shown hand-made broken scenes, one per constraint family.

Each scene is laid out block by block in the structure's cells (no solver, no simulator): the
checker must say which constraint is broken and why (the blocks it names), keep every other
check satisfied, and pass the same structure once the fault is repaired.
"""

from __future__ import annotations

from collections.abc import Sequence

import pytest

from spg.agent.checker import Check, check_scene, observe_cells
from spg.agent.constraints import (
    AdjacentDiffer,
    Alternating,
    Constraint,
    CountOf,
    Kind,
    NeighbourImplies,
    NoneOf,
    NotNear,
    Only,
    Rest,
    SameAsNeighbour,
    SameSizeAs,
    Total,
)
from spg.agent.slots import concept_slots
from spg.core.types import Box, ObjectState, Pose, Scene

EDGE = 0.05
START = (0.0, 0.0, EDGE / 2)
BOX = Box(0.0, 0.0, 0.0, 0.0, 0.0)
ANY = Kind()


def block(i: int, kind: tuple[str, str], position: tuple[float, float, float]) -> ObjectState:
    return ObjectState(i, kind[0], kind[1], BOX, Pose(position))


def cell_centre(cell: tuple[int, int, int], shift: tuple[float, float, float] = (0, 0, 0)):
    return tuple(START[k] + (cell[k] + shift[k]) * EDGE for k in range(3))


def built(concepts, concept: str, size: int, kinds: Sequence[tuple[str, str]]) -> list[ObjectState]:
    """The structure's blocks, kinds[i] in its i-th cell (build order), ids 0, 1, ..."""
    cells = [s.cell for s in concept_slots(concepts, concept, (size,), EDGE)]
    assert len(cells) == len(kinds), f"{concept}({size}) has {len(cells)} cells"
    return [block(i, k, cell_centre(c)) for i, (k, c) in enumerate(zip(kinds, cells))]


def check(
    concepts,
    concept: str,
    size: int,
    objects: Sequence[ObjectState],
    constraints: Sequence[Constraint] = (),
    filter_kind: Kind = ANY,
) -> list[Check]:
    scene = Scene(tuple(objects))
    return list(check_scene(scene, concepts, concept, (size,), START, EDGE, filter_kind, constraints, "it"))


def only_broken(checks: list[Check]) -> Check:
    """The one failed check (every other check holds)."""
    failed = [c for c in checks if not c.satisfied]
    assert len(failed) == 1, [(c.constraint, c.detail) for c in failed]
    return failed[0]


R, G, B, Y = ("red", "cube"), ("green", "cube"), ("blue", "cube"), ("yellow", "cube")


def test_neighbour_rule_broken_names_the_two_blocks(concepts):
    rule = SameAsNeighbour("color", "left")
    bad = check(concepts, "row", 4, built(concepts, "row", 4, [R, R, B, B]), [rule])
    broken = only_broken(bad)
    assert broken.constraint == rule.text()
    assert broken.detail == "blocks 2 and 1"  # block 2 is blue, the block to its left red
    assert all(c.satisfied for c in check(concepts, "row", 4, built(concepts, "row", 4, [B] * 4), [rule]))


def test_neighbour_rule_reads_its_own_direction(concepts):
    # a row has no block on top of another: "no block has the colour of the block on top" holds
    on_top = SameAsNeighbour("color", "top", same=False)
    assert all(c.satisfied for c in check(concepts, "row", 3, built(concepts, "row", 3, [R] * 3), [on_top]))
    broken = only_broken(check(concepts, "tower", 3, built(concepts, "tower", 3, [R, G, G]), [on_top]))
    assert broken.detail == "blocks 1 and 2"
    to_right = SameAsNeighbour("color", "right")
    broken = only_broken(check(concepts, "row", 3, built(concepts, "row", 3, [R, R, G]), [to_right]))
    assert broken.detail == "blocks 1 and 2"  # block 1's right neighbour is block 2


def test_neighbour_rule_on_shape(concepts):
    rule = SameAsNeighbour("shape", "left", same=False)
    bad = built(concepts, "row", 3, [("red", "cube"), ("red", "dice"), ("blue", "dice")])
    assert only_broken(check(concepts, "row", 3, bad, [rule])).detail == "blocks 2 and 1"
    good = built(concepts, "row", 3, [("red", "cube"), ("red", "dice"), ("red", "cube")])
    assert all(c.satisfied for c in check(concepts, "row", 3, good, [rule]))


def test_adjacent_differ_broken(concepts):
    rule = AdjacentDiffer("color")
    bad = check(concepts, "row", 4, built(concepts, "row", 4, [R, B, R, R]), [rule])
    assert only_broken(bad).detail in ("blocks 2 and 3", "blocks 3 and 2")
    assert all(
        c.satisfied for c in check(concepts, "row", 4, built(concepts, "row", 4, [R, B, R, B]), [rule])
    )
    # the neighbour can be in any of the six directions: a tower's two lowest blocks
    tower = check(concepts, "tower", 3, built(concepts, "tower", 3, [G, G, R]), [rule])
    assert only_broken(tower).detail in ("blocks 0 and 1", "blocks 1 and 0")


def test_neighbour_implies_broken(concepts):
    rule = NeighbourImplies("top", Kind("red"), Kind("blue"))  # every block on top of a red block is blue
    bad = check(concepts, "tower", 3, built(concepts, "tower", 3, [G, R, Y]), [rule])
    assert only_broken(bad).detail == "block 2 is yellow cube, next to block 1"
    # the condition does not hold (nothing rests on a red block but a blue one): satisfied
    for kinds in ([G, R, B], [G, G, Y], [R, B, R]):
        assert all(
            c.satisfied for c in check(concepts, "tower", 3, built(concepts, "tower", 3, kinds), [rule])
        )
    # below: the block is under the red one
    below = NeighbourImplies("below", Kind("red"), Kind("blue"))
    assert only_broken(check(concepts, "tower", 2, built(concepts, "tower", 2, [G, R]), [below])).detail == (
        "block 0 is green cube, next to block 1"
    )


def test_not_near_broken(concepts):
    rule = NotNear(Kind("green"), (Kind("blue"), Kind("yellow")))
    bad = check(concepts, "row", 4, built(concepts, "row", 4, [R, G, Y, R]), [rule])
    assert only_broken(bad).detail == "blocks 1 and 2 share a face"
    fine = built(concepts, "row", 4, [G, R, B, Y])  # the blue and yellow blocks touch each other only
    assert all(c.satisfied for c in check(concepts, "row", 4, fine, [rule]))
    # the subject is the green block, not its neighbour: a blue block next to a red one is fine
    assert all(c.satisfied for c in check(concepts, "row", 2, built(concepts, "row", 2, [B, R]), [rule]))


def test_alternation_of_values_broken(concepts):
    rule = Alternating("color", (Kind("blue"), Kind("red")))
    bad = check(concepts, "row", 4, built(concepts, "row", 4, [B, R, R, B]), [rule])
    assert only_broken(bad).detail == "the sequence blue cube, red cube, red cube, blue cube"
    # any phase: starting with red is an alternation too
    for kinds in ([B, R, B, R], [R, B, R, B]):
        assert all(c.satisfied for c in check(concepts, "row", 4, built(concepts, "row", 4, kinds), [rule]))
    # a third colour in the cycle is not an alternation of two
    assert not check(concepts, "row", 3, built(concepts, "row", 3, [B, R, G]), [rule])[1].satisfied


def test_alternation_of_three_values(concepts):
    rule = Alternating("color", (Kind("red"), Kind("green"), Kind("blue")))
    assert all(
        c.satisfied for c in check(concepts, "row", 4, built(concepts, "row", 4, [G, B, R, G]), [rule])
    )
    assert not check(concepts, "row", 4, built(concepts, "row", 4, [G, R, B, G]), [rule])[1].satisfied


def test_alternation_without_values_broken(concepts):
    rule = Alternating("color")
    bad = check(concepts, "tower", 4, built(concepts, "tower", 4, [R, G, G, R]), [rule])
    assert only_broken(bad).detail == "blocks 1 and 2"
    ok = check(concepts, "tower", 4, built(concepts, "tower", 4, [R, G, R, G]), [rule])
    assert all(c.satisfied for c in ok)


@pytest.mark.parametrize(
    "op, n, blues, holds",
    [
        ("exactly", 2, 2, True),
        ("exactly", 2, 3, False),
        ("exactly", 2, 1, False),
        ("at least", 2, 2, True),
        ("at least", 2, 1, False),
        ("at least", 2, 4, True),
        ("at most", 2, 2, True),
        ("at most", 2, 3, False),
        ("at most", 2, 0, True),
    ],
)
def test_count_at_and_around_its_bound(concepts, op, n, blues, holds):
    rule = CountOf(op, n, Kind("blue"))
    kinds = [B] * blues + [R] * (4 - blues)
    checks = check(concepts, "row", 4, built(concepts, "row", 4, kinds), [rule])
    if holds:
        assert all(c.satisfied for c in checks)
    else:
        broken = only_broken(checks)
        assert (broken.constraint, broken.detail) == (rule.text(), f"{blues} found")


def test_count_of_a_kind_with_colour_and_shape(concepts):
    rule = CountOf("exactly", 1, Kind("white", "cube"))
    kinds = [("white", "dice"), ("white", "cube"), ("red", "cube")]
    assert all(c.satisfied for c in check(concepts, "row", 3, built(concepts, "row", 3, kinds), [rule]))
    kinds = [("white", "cube"), ("white", "cube"), ("red", "cube")]
    assert (
        only_broken(check(concepts, "row", 3, built(concepts, "row", 3, kinds), [rule])).detail == "2 found"
    )


def test_only_none_and_rest_name_the_offending_block(concepts):
    lego, dice = ("red", "lego"), ("red", "dice")
    only = Only(Kind(shape="lego"))
    assert only_broken(
        check(concepts, "tower", 3, built(concepts, "tower", 3, [lego, dice, lego]), [only])
    ).detail == ("block 1")
    assert all(
        c.satisfied for c in check(concepts, "tower", 3, built(concepts, "tower", 3, [lego] * 3), [only])
    )
    none = NoneOf(Kind(shape="dice"))
    assert only_broken(
        check(concepts, "row", 3, built(concepts, "row", 3, [lego, lego, dice]), [none])
    ).detail == ("block 2")
    assert all(c.satisfied for c in check(concepts, "row", 3, built(concepts, "row", 3, [lego] * 3), [none]))
    rest = Rest(Kind("red"), (Kind("blue"),))  # every block that is not blue is red
    assert only_broken(check(concepts, "row", 4, built(concepts, "row", 4, [B, R, G, B]), [rest])).detail == (
        "block 2"
    )
    assert all(
        c.satisfied for c in check(concepts, "row", 4, built(concepts, "row", 4, [B, R, R, B]), [rest])
    )


def test_total_counts_the_blocks_in_the_structure(concepts):
    rule = Total(4)
    three = built(concepts, "row", 3, [R] * 3)
    broken = only_broken(check(concepts, "row", 3, three, [rule]))
    assert (broken.constraint, broken.detail) == ("the structure has four blocks in total", "3 blocks")
    assert all(c.satisfied for c in check(concepts, "row", 4, built(concepts, "row", 4, [R] * 4), [rule]))


def test_a_block_of_the_wrong_kind_breaks_the_structure_check(concepts):
    greens = Kind("green")
    objects = built(concepts, "row", 4, [G, G, R, G])
    structure = check(concepts, "row", 4, objects, filter_kind=greens)[0]
    assert not structure.satisfied
    assert structure.detail == "blocks [2] do not match the filter"
    assert check(concepts, "row", 4, built(concepts, "row", 4, [G] * 4), filter_kind=greens)[0].satisfied
    # a filter on the shape
    dice = built(concepts, "row", 2, [("green", "dice"), ("green", "cube")])
    assert check(concepts, "row", 2, dice, filter_kind=Kind(shape="dice"))[0].detail == (
        "blocks [1] do not match the filter"
    )


def test_an_empty_cell_breaks_the_structure_check(concepts):
    objects = built(concepts, "tower", 4, [R] * 4)
    gone = [o for o in objects if o.id != 3]
    structure = check(concepts, "tower", 4, gone)[0]
    assert (structure.satisfied, structure.detail) == (False, "1 of 4 cells empty")
    both = [o if o.id != 0 else block(0, G, o.pose.position) for o in gone]
    assert check(concepts, "tower", 4, both, filter_kind=Kind("red"))[0].detail == (
        "1 of 4 cells empty; blocks [0] do not match the filter"
    )


def test_a_block_out_of_its_cell_is_not_in_it(concepts):
    cells = [s.cell for s in concept_slots(concepts, "row", (3,), EDGE)]
    objects = built(concepts, "row", 3, [R] * 3)
    for axis in range(3):
        shift = tuple(0.3 if k == axis else 0.0 for k in range(3))
        moved = [o if o.id != 1 else block(1, R, cell_centre(cells[1], shift)) for o in objects]  # type: ignore[arg-type]
        seen = observe_cells(Scene(tuple(moved)), cells, START, EDGE)
        assert cells[1] not in seen, f"a block 0.3 edges off on axis {axis} was taken as in its cell"
        assert check(concepts, "row", 3, moved)[0].detail == "1 of 3 cells empty"
        nudged = [o if o.id != 1 else block(1, R, cell_centre(cells[1], (-0.2, 0.2, -0.2))) for o in objects]
        assert observe_cells(Scene(tuple(nudged)), cells, START, EDGE)[cells[1]].id == 1


def test_each_cell_takes_the_nearest_block(concepts):
    cells = [s.cell for s in concept_slots(concepts, "row", (2,), EDGE)]
    near = block(5, G, cell_centre(cells[0], (0.1, 0.0, 0.0)))
    far = block(6, B, cell_centre(cells[0], (0.2, 0.0, 0.0)))
    for objects in ([near, far], [far, near]):
        seen = observe_cells(Scene(tuple(objects)), cells, START, EDGE)
        assert seen[cells[0]].id == 5
        assert cells[1] not in seen
    assert observe_cells(Scene(()), cells, START, EDGE) == {}


def test_same_size_as_the_existing_structure(concepts):
    rule = SameSizeAs("tower", Kind("yellow", "lego"))
    existing = [block(10 + k, ("yellow", "lego"), (0.4, 0.3, EDGE / 2 + k * EDGE)) for k in range(3)]
    three = built(concepts, "tower", 3, [("green", "dice")] * 3)
    assert all(c.satisfied for c in check(concepts, "tower", 3, three + existing, [rule]))
    four = built(concepts, "tower", 4, [("green", "dice")] * 4)
    broken = only_broken(check(concepts, "tower", 4, four + existing, [rule]))
    assert broken.detail == "the existing one has size 3, the new one 4"
    # the structure built is never taken as the existing one (its blocks are excluded)
    own = built(concepts, "tower", 4, [("yellow", "lego")] * 4)
    assert only_broken(check(concepts, "tower", 4, own + existing, [rule])).detail == (
        "the existing one has size 3, the new one 4"
    )
    assert only_broken(check(concepts, "tower", 2, built(concepts, "tower", 2, [R, R]), [rule])).detail == (
        "the existing one has size 0, the new one 2"
    )


def test_several_constraints_only_the_broken_one_fails(concepts):
    rules = [
        SameAsNeighbour("color", "left"),
        CountOf("exactly", 4, Kind("blue")),
        NoneOf(Kind(shape="dice")),
        Total(4),
    ]
    objects = built(concepts, "row", 4, [B, B, B, ("blue", "dice")])
    broken = only_broken(check(concepts, "row", 4, objects, rules))
    assert (broken.constraint, broken.detail) == (rules[2].text(), "block 3")
    checks = check(concepts, "row", 4, objects, rules)
    assert [c.constraint for c in checks] == ["the structure: it", *(r.text() for r in rules)]
    assert all(c.detail == "" for c in checks if c.satisfied)


def test_neighbour_rule_along_the_depth_axis(concepts):
    # a column goes to the front (-y): block k+1 is "the block in front of" block k
    in_front = SameAsNeighbour("color", "front")
    cells = [s.cell for s in concept_slots(concepts, "column", (3,), EDGE)]
    assert cells == [(0, 0, 0), (0, -1, 0), (0, -2, 0)]
    good = built(concepts, "column", 3, [G, G, G])
    assert all(c.satisfied for c in check(concepts, "column", 3, good, [in_front]))
    bad = built(concepts, "column", 3, [G, G, R])
    assert only_broken(check(concepts, "column", 3, bad, [in_front])).detail == "blocks 1 and 2"
    behind = SameAsNeighbour("color", "back")
    assert only_broken(check(concepts, "column", 3, bad, [behind])).detail == "blocks 2 and 1"


def test_a_constraint_without_a_check_is_an_error_naming_it(concepts):
    objects = built(concepts, "row", 2, [R, R])
    with pytest.raises(TypeError, match=r"no check for 'levitating'"):
        check(concepts, "row", 2, objects, ["levitating"])  # type: ignore[list-item]
