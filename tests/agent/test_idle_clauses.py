"""Clauses that carry nothing to read (spg.agent.idle_clauses): ignored around a request that reads
on its own, and said so; unknown words, misspelt words and words inside the request still refused."""

import pytest

from spg.agent.constraints import Kind, NoneOf, SameSizeAs
from spg.agent.idle_clauses import idle_run
from spg.agent.plain_english import read_plain
from spg.agent.reading import InstructionError, read_instruction


@pytest.mark.parametrize(
    "text, concept, sizes, kind, ignored",
    [
        ("my kid wants a tower of size 3 in red", "tower", (3,), Kind("red"), {"my", "kid", "wants"}),
        ("build a row of size 4 for the school project", "row", (4,), Kind(), {"school", "project"}),
        (
            "Hi robot! A column of size 3, green dice, if you have them.",
            "column",
            (3,),
            Kind("green", "dice"),
            {"if"},
        ),
        ("My friend asked for this. A staircase of size 3.", "staircase", (3,), Kind(), {"asked"}),
        ("my little one wants a pyramid of size 2", "pyramid", (2,), Kind(), {"little", "wants"}),
    ],
)
def test_idle_clauses_are_ignored_and_said(
    text: str, concept: str, sizes: tuple[int, ...], kind: Kind, ignored: set[str]
) -> None:
    r = read_plain(text)
    assert (r.concept, r.sizes, r.kind) == (concept, sizes, kind)
    assert ignored <= set(r.ignored)


def test_a_reference_with_an_idle_tail_reads() -> None:
    r = read_plain("Make a tower of green dice as tall as the tower of white dice that is already there.")
    assert r.constraints == (SameSizeAs("tower", Kind("white", "dice")),)
    assert "already" in r.ignored


@pytest.mark.parametrize(
    "text, word",
    [
        ("build a tower of size 3 and frobnicate it", "frobnicate"),  # an unknown verb in a clause
        ("my kid frobnicates a tower of size 3", "frobnicates"),  # unknown word in a leading clause
        ("build a tower of size 3 for my kid, in rde", "rde"),  # a misspelt colour in a trailing one
        ("my kid wants a towr of size 3", "towr"),  # a misspelt concept after an idle clause
        ("build a tower of size 3 using the kid cubes", "kid"),  # an idle word inside the request
        ("build a tower of size 3, if you have zorbly ones", "zorbly"),  # one unknown word spoils it
    ],
)
def test_unknown_words_are_still_refused(text: str, word: str) -> None:
    with pytest.raises(InstructionError) as got:
        read_instruction(text)
    assert word in str(got.value)


def test_an_idle_run_needs_an_edge() -> None:
    toks = "a tower for my kid of size 3".split()
    assert not idle_run(toks, (2, 5), lambda i: False)  # inside the request: no clause
    toks = "a tower of size 3 for my kid".split()
    assert idle_run(toks, (5, 8), lambda i: False)  # at the end: a clause
    assert not idle_run("a tower of size 3 for my frob".split(), (5, 8), lambda i: False)


def test_none_phrasings() -> None:
    for text in (
        "a row of size 4, but leave out anything green",
        "a row of size 4 with nothing green in it",
        "A row of size 4. Nothing green, please.",
    ):
        assert read_plain(text).constraints == (NoneOf(Kind("green")),), text


def test_no_idle_word_carries_meaning() -> None:
    """An idle word is no colour, number, place, direction or constraint cue (else a clause holding
    one could be dropped); block nouns ("one", "thing") and "of" may be idle."""
    from spg.agent.clause_cues import _CUE_TABLE
    from spg.agent.direction_phrases import _SIDES
    from spg.agent.idle_clauses import IDLE_WORDS
    from spg.agent.phrase_slots import COLOUR_WORDS, NUMBERS

    meaning = {w for w in _CUE_TABLE if " " not in w} | set(COLOUR_WORDS) | set(NUMBERS) | set(_SIDES)
    assert IDLE_WORDS & meaning <= {"one"}


def test_a_place_after_the_request_is_not_idle() -> None:
    with pytest.raises(InstructionError, match="left"):
        read_instruction("please build a tower of size 3 on the left")


def test_understood_names_the_whole_clause() -> None:
    r = read_instruction("Hi robot! A column of size 3, green dice, if you have them.")
    assert '(ignored: "if you have them")' in r.understood()
    r = read_instruction("my little one wants a column 5 long, in orange dice")
    assert '(ignored: "my little one wants")' in r.understood()
