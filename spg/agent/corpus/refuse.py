"""The must-refuse part of the corpus: instructions `spg do` has to refuse, and how.

Kinds: `unknown_word` (a word that is no colour, shape, concept or part of a phrase; a misspelt
one gets a suggestion), `nonsense` (nothing to build), `bad_size` (a size no structure can have),
`no_size` (the size is not said), `conflict` (two object filters). `words` are the words the
one-line message must quote; `suggestion` a text the message's "did you mean: ..." must hold
(None: no suggestion expected).
"""

from __future__ import annotations

from spg.agent.corpus.entries import Json, refusal


def refuse_entries() -> list[Json]:
    """Every must-refuse entry."""
    r = refusal
    return [
        r("build a towr of size 3 using red cubes", "unknown_word", ["towr"], "tower"),
        r("build a tower of size 3 using rde cubes", "unknown_word", ["rde"], "red"),
        r("make a staircse of size 4", "unknown_word", ["staircse"], "staircase"),
        r("build a pyrmid of height 3 out of green dice", "unknown_word", ["pyrmid"], "pyramid"),
        r("build a row of size 4 using purpel blocks", "unknown_word", ["purpel"], "purple"),
        r("stack 4 yelow cubes", "unknown_word", ["yelow"], "yellow"),
        r("build a tower of size 3 using gren lego", "unknown_word", ["gren"], "green"),
        r("build a colum of size 3", "unknown_word", ["colum"], "column"),
        r("build a tower of size 3 with blue cubse", "unknown_word", ["cubse"], "cubes"),
        r("build a tower of size 4 such that the bottom block is whtie", "unknown_word", ["whtie"], "white"),
        r("build a row of size 4 with alternating red and bleu blocks", "unknown_word", ["bleu"], "blue"),
        r("build a pyramid of size 3 using teal blocks", "unknown_word", ["teal"], None),
        r("build a tower of size 3 using sparkly cubes", "unknown_word", ["sparkly"], None),
        r("build a tower of size 3 and frobnicate it", "unknown_word", ["frobnicate"], None),
        r("build a tower of size 3. Blocks must be frobnicated.", "unknown_word", ["frobnicated"], None),
        r("build a row of size 3 such that the blocks are zorbly", "unknown_word", ["zorbly"], None),
        r("build a boundry of size 3", "unknown_word", ["boundry"], "boundary"),
        r("build an inverted stiarcase of size 3", "unknown_word", ["stiarcase"], "staircase"),
        r("asdf qwerty zxcv", "nonsense", ["asdf"], None),
        r("hello there", "nonsense", ["hello"], None),
        r("what is the weather like today?", "nonsense", ["weather"], None),
        r("sing me a song about blocks", "nonsense", ["sing"], None),
        r("red green blue", "nonsense", ["red green blue"], None),
        r("please", "nonsense", ["please"], None),
        r("42", "nonsense", ["42"], None),
        r("build a tower of size 0", "bad_size", ["0"], None),
        r("make a row of zero blocks", "bad_size", ["0"], None),
        r("build a staircase of size 0 using red cubes", "bad_size", ["0"], None),
        r("build a tower of size 500", "bad_size", ["500"], None),
        r("build a row of 1000 cubes", "bad_size", ["1000"], None),
        r("build a staircase of 8 blocks", "bad_size", ["8"], "6 or 10"),
        r("build a pyramid of 10 blocks", "bad_size", ["10"], "9 or 16"),
        r("build a pyramid whose base is 6 blocks wide", "bad_size", ["6"], "5 or 7"),
        r("build a staircase of 2 blocks", "bad_size", ["2"], "1 or 3"),
        r("build a tower", "no_size", ["tower"], "a tower of size 3"),
        r(
            "make me a staircase out of red cubes",
            "no_size",
            ["staircase"],
            "a staircase of size 3 using red cubes",
        ),
        r("could you build a pyramid please?", "no_size", ["pyramid"], "a pyramid of size 3"),
        r("build a row such that the first block is red", "no_size", ["row"], "a row of size 3"),
        r("build a tower of size 3 using red cubes and blue dice", "conflict", ["red", "blue"], None),
        r("build a tower of size three and a half", "unknown_word", ["half"], None),
    ]
