"""The reader's third pass (issue 29): every everyday name of a concept (spg.agent.concept_names),
questions and hedges, glue-word typos, a diagonal's angle said apart, and clause edges
("so that", "make sure", a trailing cue). Must-read and must-refuse cases are separate tests."""

import pytest

from spg.agent.concept_names import NAMES, concept_names
from spg.agent.constraints import AdjacentDiffer, AllDifferent, Alternating, Kind, Near, NotNear, Position
from spg.agent.reading import InstructionError, read_instruction


def _read(text: str):
    return read_instruction(text, allow_new=False)


@pytest.mark.parametrize(
    "name, concept",
    [
        ("border", "boundary"),
        ("square frame", "boundary"),
        ("outline", "boundary"),
        ("reversed row", "inverted_row"),
        ("backwards line", "inverted_row"),
        ("upside down stairs", "inverted_staircase"),
        ("mirrored column", "inverted_column"),
        ("flight of steps", "staircase"),
        ("pillar", "tower"),
        ("archway", "arch_bridge"),
        ("triangle", "pyramid"),
        ("cross shape", "x"),
        ("diagonal line at 135 degrees", "diagonal_135"),
    ],
)
def test_everyday_names_read_as_their_concept(name, concept):
    r = _read(f"build a {name} of size 3 using red cubes")
    assert r.concept == concept and r.sketch.sizes == (3,) and not r.ignored


def test_every_concept_has_names_and_every_name_one_concept():
    table = concept_names()
    concepts = set(table.values())
    assert len(concepts) == 15
    for concept, names in NAMES.items():
        assert all(table[tuple(n.split())] == concept for n in names)


@pytest.mark.parametrize(
    "text",
    [
        "Is it possible to build a tower of size 3 with red cubes?",
        "would it be possible to build a tower of size 3 with red cubes",
        "can I get a tower of size 3 with red cubes",
        "how about a tower of size 3 with red cubes",
        "ok so maybe build a tower of size 3 with red cubes, thx",
        "build teh tower of size 3 wiht red cubes",
        "TOWER OF SIZE 3 WITH RED CUBES!!!",
    ],
)
def test_questions_hedges_and_typos_of_glue_words_are_read(text):
    r = _read(text)
    assert (r.concept, r.sketch.sizes, r.sketch.color, r.sketch.shape) == ("tower", (3,), "red", "cube")


@pytest.mark.parametrize(
    "text, constraint",
    [
        (
            "build a row of size 4 and make sure the orange blocks never touch the green ones",
            NotNear(Kind("orange"), (Kind("green"),)),
        ),
        ("stack 4 blocks so that no two of them have the same colour", AllDifferent("color")),
        (
            "build a boundary of size 3 where no two blocks next to each other share a colour",
            AdjacentDiffer("color"),
        ),
        ("build a pyramid of size 3 whose bottom layer is green", Position("bottom", Kind("green"))),
        (
            "build a tower of height 4 in green and white, alternating",
            Alternating("color", (Kind("green"), Kind("white"))),
        ),
        (
            "build a row of size 4 where the red blocks border the blue ones",
            Near(Kind("red"), (Kind("blue"),)),
        ),
        (
            "build a column of size 4 and don't let two blue blocks touch",
            NotNear(Kind("blue"), (Kind("blue"),)),
        ),
    ],
)
def test_clause_edges_and_verbs_that_are_also_names(text, constraint):
    r = _read(text)
    assert constraint in r.constraints
    assert r.sketch.color == "any"  # the kinds of a constraint are not the object filter


def test_a_name_after_a_block_noun_or_a_number_is_not_a_concept():
    assert _read("build a staircase with 5 steps").sketch.sizes == (5,)
    r = _read("build a row of size 4 where the red blocks border the blue ones")
    assert r.concept == "row"


def test_unknown_words_around_a_known_name_are_still_refused():
    with pytest.raises(InstructionError, match='did not understand "frobnicate"'):
        _read("is it possible to frobnicate a tower of size 3")
    with pytest.raises(InstructionError, match='did not understand "cross"'):
        _read("build a tower of size 3 where the blocks cross")


def test_a_diagonal_at_an_angle_no_concept_has_is_refused():
    with pytest.raises(InstructionError, match="no diagonal at 50 degrees") as err:
        _read("build a diagonal of size 3 at 50 degrees")
    assert "\n" not in str(err.value)


def test_misspelt_content_words_are_not_fixed_silently():
    with pytest.raises(InstructionError, match='did you mean "blue"'):
        _read("build teh tower of size 3 wiht blu cubes")
    with pytest.raises(InstructionError, match='unknown colour word "teal"'):
        _read("build a tower of size 3 such that exactly 2 blocks are teal")


@pytest.mark.parametrize(
    "text, sizes, colour, shape",
    [
        ("tower 4 red", (4,), "red", "any"),
        ("row:5 blue dice", (5,), "blue", "dice"),
        ("Border 3. Purple.", (3,), "purple", "any"),
        ("stairs x4 in cyan", (4,), "cyan", "any"),
        (
            "Hi robot! Today I'd like you to help me. Please build a tower of size 3. Thanks a lot!",
            (3,),
            "any",
            "any",
        ),
        (
            "Construct a tower structure with a height parameter of 3, utilising red cube objects.",
            (3,),
            "red",
            "cube",
        ),
        ("build tower size 3 with red cube", (3,), "red", "cube"),
    ],
)
def test_terse_chatty_and_formal_typing_is_read(text, sizes, colour, shape):
    r = _read(text)
    assert (r.sketch.sizes, r.sketch.color, r.sketch.shape) == (sizes, colour, shape)


def test_symbols_and_place_lists_are_read():
    r = _read("tower 4 alternating red/blue")
    assert r.constraints == (Alternating("color", (Kind("red"), Kind("blue"))),)
    r = _read("make a row of size 5 that starts and ends with a yellow block")
    assert set(r.constraints) == {Position("first", Kind("yellow")), Position("last", Kind("yellow"))}
    assert _read("a tower (size 3) of blue dice").sketch.sizes == (3,)


def test_terse_and_chatty_unknown_words_are_still_refused():
    with pytest.raises(InstructionError, match='did not understand "zorp"'):
        _read("tower 4 zorp")
    with pytest.raises(InstructionError, match='did not understand "frobnicate"'):
        _read("Hi robot! Please frobnicate. Build a tower of size 3.")
    with pytest.raises(InstructionError, match="no diagonal at 50 degrees"):
        _read("build a line of size 4 at 50 degrees")
