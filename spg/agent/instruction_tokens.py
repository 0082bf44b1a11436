"""The words of an instruction as the reader reads them: misspelt glue words put right (a fixed
table, never a colour or a concept's name) and a diagonal's angle said apart from "diagonal"
joined to it ("a diagonal of size 4 at 225 degrees" -> diagonal_225)."""

from __future__ import annotations

from spg.agent.concept_names import ANGLES
from spg.agent.direction_phrases import direction_to_concept
from spg.agent.word_patterns import tokens_of

# Misspellings of the glue words people type fast (never of a colour or a concept's name: those
# are refused with a "did you mean" suggestion).
TYPOS: dict[str, str] = {
    typo: word
    for word, typos in (
        ("the", "teh hte th"),
        ("with", "wiht wtih iwth wih wit"),
        ("using", "usign uisng useing usng"),
        ("size", "sise szie siez sizee"),
        ("of", "fo"),
        ("and", "adn nad"),
        ("you", "u yu"),
        ("your", "ur"),
        ("please", "pleas plese pleae"),
        ("build", "bulid biuld buidl buld bild"),
        ("make", "mkae amke"),
        ("blocks", "blcoks bloks blokcs blosk"),
        ("block", "blcok blok"),
        ("colour", "colur coulor collor"),
        ("color", "colr"),
        ("where", "wher whre"),
        ("every", "evry"),
        ("should", "shoud shuold"),
        ("thanks", "thnks thanx"),
    )
    for typo in typos.split()
}


_ANGLES = frozenset(ANGLES)
# words that may say the angle of a diagonal said apart from it ("at 45 degrees", "tilted 45 degrees")
_ANGLE_LEADS: tuple[tuple[str, ...], ...] = tuple(
    tuple(w.split())
    for w in (
        "at an angle of",
        "at angle",
        "at",
        "of",
        "angled at",
        "angled",
        "tilted at",
        "tilted",
        "going at",
        "pointing at",
        "pointing",
        "running at",
        "oriented at",
        "slanted at",
        "sloping at",
        "inclined at",
        "at a",
        "with angle",
        "angle",
        "with an angle of",
        "",
    )
)


def angle_to_diagonal(toks: list[str]) -> tuple[list[str], str]:
    """'a diagonal (or line) of size 4 at 225 degrees': the angle said apart from "diagonal" names
    the diagonal ("diagonal_225"), its words taken out; any other text is returned as it is. The
    second value is an angle said that no diagonal has ("50"), else ""."""
    word = "diagonal" if "diagonal" in toks else "line" if "line" in toks else ""
    if not word:
        return toks, ""
    i = toks.index(word)
    if (
        toks[i + 1 : i + 2]
        and toks[i + 1] in _ANGLES
        or i > 0
        and toks[i - 1] in ("degree", "degrees", "deg")
    ):
        return toks, ""
    if i > 0 and toks[i - 1] in _ANGLES:
        return toks, ""
    for j in range(i + 1, len(toks)):
        for lead in _ANGLE_LEADS:
            k = j + len(lead)
            if (
                tuple(toks[j:k]) == lead
                and toks[k : k + 1]
                and toks[k].isdigit()
                and toks[k + 1 : k + 2]
                and toks[k + 1] in ("degree", "degrees", "deg")
            ):
                if toks[k] not in _ANGLES:
                    return toks, toks[k]
                rest = k + 3 if toks[k + 2 : k + 3] == ["angle"] else k + 2
                return [*toks[:i], f"diagonal_{toks[k]}", *toks[i + 1 : j], *toks[rest:]], ""
    return toks, ""


def instruction_tokens(text: str) -> tuple[list[str], str]:
    """The tokens of an instruction (spg.agent.word_patterns.tokens_of) with typos put right and a
    diagonal's angle joined to it; and an angle no diagonal has, if one was said ("" if none)."""
    return angle_to_diagonal(direction_to_concept([TYPOS.get(t, t) for t in tokens_of(text)]))
