"""The constraint kinds of everyday instructions: Z3 encodes them, the checker re-checks them on a
scene, and says which constraint failed and why on a scene that breaks it."""

import pytest

from spg.agent.checker import check_scene
from spg.agent.constraint_json import constraints_from_json
from spg.agent.constraints import (
    AllDifferent,
    AllSame,
    BaseWidth,
    Kind,
    Near,
    Position,
    constraint_json,
    place_indices,
)
from spg.agent.find_size import SceneBlock
from spg.agent.slots import concept_slots, size_for_base_width
from spg.agent.solver import solve
from spg.concepts import paper_concepts
from spg.core.errors import CannotBeDoneError
from spg.core.types import Box, ObjectState, Pose, Scene

EDGE = 0.05
START = (0.0, 0.0, EDGE / 2)


@pytest.fixture(scope="module")
def concepts():
    return paper_concepts()


def _scene(concepts, concept, size, colours, shapes=None):
    """Blocks standing exactly in the structure's cells, coloured in build order."""
    cells = [s.cell for s in concept_slots(concepts, concept, (size,), EDGE)]
    shapes = shapes or ["cube"] * len(cells)
    objects = []
    for i, (c, colour, shape) in enumerate(zip(cells, colours, shapes)):
        pos = (START[0] + c[0] * EDGE, START[1] + c[1] * EDGE, START[2] + c[2] * EDGE)
        objects.append(ObjectState(i, colour, shape, Box(0, 0, 0, 0, 1), Pose(pos)))
    return Scene(tuple(objects))


def _checks(concepts, scene, concept, size, constraints):
    got = check_scene(scene, concepts, concept, (size,), START, EDGE, Kind(), constraints, "s")
    assert got[0].satisfied, got[0]
    return {c.constraint: c for c in got[1:]}


def test_places_in_build_order_and_in_space(concepts):
    tower = [s.cell for s in concept_slots(concepts, "tower", (4,), EDGE)]
    assert place_indices("first", tower) == (0,) and place_indices("last", tower) == (3,)
    assert place_indices("middle", tower) == (1, 2)
    assert place_indices("bottom", tower) == (0,) and place_indices("top", tower) == (3,)
    pyramid = [s.cell for s in concept_slots(concepts, "pyramid", (2,), EDGE)]
    assert place_indices("bottom", pyramid) == (0, 1, 2) and place_indices("top", pyramid) == (3,)


def test_position_checked_and_failure_named(concepts):
    c = Position("bottom", Kind("white"))
    good = _scene(concepts, "tower", 3, ["white", "red", "red"])
    bad = _scene(concepts, "tower", 3, ["red", "white", "red"])
    assert _checks(concepts, good, "tower", 3, [c])[c.text()].satisfied
    check = _checks(concepts, bad, "tower", 3, [c])[c.text()]
    assert not check.satisfied and check.detail == "block 0 there is red cube"
    top = Position("top", Kind("white"))
    assert not _checks(concepts, good, "tower", 3, [top])[top.text()].satisfied


def test_all_same_and_all_different_checked(concepts):
    same, diff = AllSame("color"), AllDifferent("color")
    mixed = _scene(concepts, "row", 3, ["red", "blue", "red"])
    checks = _checks(concepts, mixed, "row", 3, [same, diff])
    assert (
        not checks[same.text()].satisfied and checks[same.text()].detail == "block 1 is blue, block 0 is red"
    )
    assert not checks[diff.text()].satisfied and checks[diff.text()].detail == "blocks 0 and 2 are both red"
    distinct = _scene(concepts, "row", 3, ["red", "blue", "green"])
    checks = _checks(concepts, distinct, "row", 3, [same, diff])
    assert checks[diff.text()].satisfied and not checks[same.text()].satisfied
    uniform = _scene(concepts, "row", 3, ["red"] * 3)
    assert _checks(concepts, uniform, "row", 3, [same])[same.text()].satisfied


def test_near_checked(concepts):
    c = Near(Kind("green"), (Kind("blue"),))
    ok = _scene(concepts, "row", 4, ["green", "blue", "red", "red"])
    lonely = _scene(concepts, "row", 4, ["green", "red", "blue", "red"])
    assert _checks(concepts, ok, "row", 4, [c])[c.text()].satisfied
    check = _checks(concepts, lonely, "row", 4, [c])[c.text()]
    assert not check.satisfied and "block 0" in check.detail and "blue" in check.detail


def test_base_width_solved_by_executing_the_concept(concepts):
    assert size_for_base_width(concepts, "pyramid", 7, EDGE) == 4
    with pytest.raises(CannotBeDoneError, match="did you mean 5 or 7 blocks wide"):
        size_for_base_width(concepts, "pyramid", 6, EDGE)
    scene = _scene(concepts, "pyramid", 2, ["red"] * 4)
    assert _checks(concepts, scene, "pyramid", 2, [BaseWidth(3)])[BaseWidth(3).text()].satisfied
    assert not _checks(concepts, scene, "pyramid", 2, [BaseWidth(5)])[BaseWidth(5).text()].satisfied


def _blocks(colours):
    return [SceneBlock(i, c, "cube", (0.0, 0.0, 0.0)) for i, c in enumerate(colours)]


def test_z3_encodes_the_new_kinds(concepts):
    slots = concept_slots(concepts, "tower", (3,), EDGE)
    blocks = _blocks(["red", "red", "red", "blue", "green", "white"])
    got = solve(slots, [Position("bottom", Kind("white")), Position("top", Kind("green"))], blocks, "t")
    assert got.kinds[0] == ("white", "cube") and got.kinds[-1] == ("green", "cube")
    distinct = solve(slots, [AllDifferent("color")], blocks, "t")
    assert len({k[0] for k in distinct.kinds}) == 3
    same = solve(slots, [AllSame("color")], blocks, "t")
    assert {k[0] for k in same.kinds} == {"red"}
    row = concept_slots(concepts, "row", (3,), EDGE)
    near = solve(row, [Near(Kind("green"), (Kind("blue"),)), Position("first", Kind("green"))], blocks, "r")
    assert near.kinds[1][0] == "blue"


def test_z3_names_the_conflicting_new_kinds(concepts):
    slots = concept_slots(concepts, "tower", (3,), EDGE)
    two_colours = _blocks(["red", "red", "blue", "blue"])
    with pytest.raises(CannotBeDoneError, match="every block has a different color"):
        solve(slots, [AllDifferent("color")], two_colours, "a tower")
    with pytest.raises(
        CannotBeDoneError, match="unsatisfiable.*bottom layer.*all blocks have the same color"
    ):
        solve(
            slots,
            [Position("bottom", Kind("red")), Position("top", Kind("blue")), AllSame("color")],
            two_colours,
            "a tower",
        )


def test_new_kinds_round_trip_through_json():
    cs = [
        Position("middle", Kind("yellow")),
        AllSame("shape"),
        AllDifferent("color"),
        Near(Kind("green"), (Kind("blue"), Kind("red", "cube"))),
        BaseWidth(7),
    ]
    data = [{"kind": d["kind"], "args": d["args"]} for d in map(constraint_json, cs)]
    assert constraints_from_json(data) == cs


def test_a_kind_in_words_singular_and_plural():
    assert [Kind("red", "cube").text(p) for p in (False, True)] == ["red cube", "red cubes"]
    assert [Kind("blue", "dice").text(p) for p in (False, True)] == ["blue die", "blue dice"]
    assert [Kind().text(p) for p in (False, True)] == ["block", "blocks"]
    # a shape word learned later (spg.perception.new_shape_word) is not turned into "blocks"
    assert Kind("red", "prism").text(True) == "red prisms"
