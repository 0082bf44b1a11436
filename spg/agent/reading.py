"""Reading an instruction: the build part (a task sketch) and its constraints, in canonical English.

The reader of everyday phrasings (spg.agent.plain_english: word patterns and clause cues, one
pass, no parser) reads it. It reads every phrasing the lark grammars (spg/sketch,
constraints.lark) read, so they are not tried on the reading path any more: loading them took
~200 ms, which every refusal paid. A refusal names the words and offers the closest reading it
can build.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import Sequence

from spg.agent.clause_cues import GLUE
from spg.agent.constraints import (
    SIZE_CONSTRAINTS,
    Constraint,
    CountOf,
    Kind,
    Position,
    Rest,
    SameSizeAs,
    kinds_of,
)
from spg.agent.phrase_slots import ANY_SHAPE_WORDS, RESERVED, SHAPE_WORDS
from spg.agent.plain_english import ReadFailure, close_word, read_plain
from spg.agent.word_patterns import tokens_of
from spg.core.errors import BadInputError
from spg.sketch.types import ANY, Sketch, SketchError
from spg.world.config import COLORS, HELD_OUT_COLORS

KNOWN_COLOURS: tuple[str, ...] = COLORS + HELD_OUT_COLORS


class InstructionError(BadInputError):
    """An instruction that cannot be read (exit 2); the message names the words not understood.

    kind: unknown_word, nonsense, bad_size, no_size or conflict.
    """

    def __init__(self, message: str, kind: str = "unknown_word") -> None:
        super().__init__(message)
        self.kind = kind


def program_name(concept: str) -> str:
    """A concept's program name (spg.lang.program.program_name, imported when needed)."""
    from spg.lang.program import program_name as name

    return name(concept)


@dataclass(frozen=True)
class Reading:
    """What the agent read: the build part and the constraints, in the order written."""

    text: str
    sketch: Sketch
    constraints: tuple[Constraint, ...]
    reader: str = "grammar"
    reader_model: str = ""
    ignored: tuple[str, ...] = ()
    name_words: tuple[str, ...] = ()

    @property
    def concept(self) -> str:
        """The concept to build, as a program name."""
        return program_name(self.sketch.concept)

    @property
    def filter_kind(self) -> Kind:
        """The build part's object filter as a Kind."""
        s = self.sketch
        return Kind(None if s.color == ANY else s.color, None if s.shape == ANY else s.shape)

    @property
    def size_references(self) -> tuple[SameSizeAs, ...]:
        """The find_size references ("as tall as the existing tower of white dice")."""
        return tuple(c for c in self.constraints if isinstance(c, SameSizeAs))

    @property
    def concepts_needed(self) -> tuple[str, ...]:
        """Every concept the instruction names (to build, and to recognise in the scene)."""
        names = [self.concept] + [program_name(r.concept) for r in self.size_references]
        return tuple(dict.fromkeys(names))

    def understood(self, sizes: tuple[int, ...] | None = None) -> str:
        """The instruction in canonical English (with the resolved sizes when given)."""
        sizes = sizes if sizes is not None else self.sketch.sizes
        what = self.sketch.concept.replace("_", " ")
        size = f" of size {' by '.join(map(str, sizes))}" if sizes else ""
        kind = self.filter_kind
        blocks = kind.text(plural=True) if (kind.color or kind.shape) else "any blocks"
        article = "an" if what[:1] in "aeiou" or what == "x" else "a"
        text = f"Build {article} {what}{size} using {blocks}"
        sized = [c.text() for c in self.constraints if isinstance(c, SIZE_CONSTRAINTS)]
        if sized:
            text += " (" + "; ".join(sized) + ")"
        others = [c.text() for c in self.constraints if not isinstance(c, SIZE_CONSTRAINTS)]
        if others:
            text += ", such that " + "; ".join(others)
        if self.ignored:
            text += f' (ignored: "{" ".join(self.ignored)}")'
        return text + "."


def _check_colours(sketch: Sketch, constraints: list[Constraint], text: str) -> None:
    """Every colour word must be a colour the world has (a misspelt one gets a suggestion)."""
    colours = [sketch.color] if sketch.color != ANY else []
    colours += [k.color for c in constraints for k in kinds_of(c) if k.color]
    for colour in colours:
        if colour not in KNOWN_COLOURS:
            word = colour.replace("_", " ")
            close = close_word(word, {})
            hint = _suggestion(text, word, close) if close in KNOWN_COLOURS else ""
            raise InstructionError(
                f'unknown colour word "{word}" in "{text}"'
                + (hint or f" (known colours: {', '.join(KNOWN_COLOURS)})")
            )


def _fill_rest(constraints: list[Constraint], text: str) -> list[Constraint]:
    """'the rest red': the rest are the blocks not of the kinds counted (or placed) before it."""
    out: list[Constraint] = []
    for c in constraints:
        if isinstance(c, Rest) and not c.others:
            counted = tuple(dict.fromkeys(p.subject for p in out if isinstance(p, (CountOf, Position))))
            if not counted:
                raise InstructionError(f'cannot read "{text}": "the rest" needs a count before it')
            c = Rest(c.subject, counted)
        out.append(c)
    return out


def _known(concepts: Sequence[str]) -> dict[tuple[str, ...], str]:
    """Concept names by their words ('arch_bridge' -> ('arch', 'bridge'))."""
    return {w: c for c in concepts for w in ((c,), tuple(c.split("_")))}


def _suggestion(text: str, wrong: str, right: str | None, known: Sequence[str] = ()) -> str:
    """'; did you mean "red": a tower of size 3 using red cubes?' when the fixed text reads."""
    if not right:
        return ""
    fixed = re.sub(rf"(?i)\b{re.escape(wrong)}\b", right, text, count=1)
    try:
        reading = read_instruction(fixed, known, suggest=False)
    except (InstructionError, SketchError):
        return f'; did you mean "{right}"?'
    return f'; did you mean "{right}": {_canonical(reading)}?'


def _canonical(reading: Reading, sizes: tuple[int, ...] | None = None) -> str:
    """'a tower of size 3 using red cubes' (the reading's canonical English, as a phrase)."""
    text = reading.understood(sizes)
    return text[len("Build ") :].rstrip(".") if text.startswith("Build ") else text.rstrip(".")


def _dropped(text: str, words: Sequence[str], known: Sequence[str]) -> str:
    """'; did you mean: a tower of size 4 using green cubes?' read without the words not understood."""
    fixed = text
    for w in words:
        fixed = re.sub(rf"(?i)\b{re.escape(w)}\b", " ", fixed, count=1)
    try:
        reading = read_instruction(fixed, known, suggest=False)
    except (InstructionError, SketchError):
        return ""
    return f"; did you mean: {_canonical(reading)}?"


def read_instruction(
    text: str, known_concepts: Sequence[str] = (), allow_new: bool = True, suggest: bool = True
) -> Reading:
    """Read an instruction; InstructionError (exit 2) names what could not be understood.

    known_concepts: the library's concept names (the paper's are always known); allow_new: a
    word close to a known concept's name may name a new one (demonstrations are given);
    suggest: offer the closest reading on refusal.
    """
    try:
        plain = read_plain(text, _known(known_concepts), allow_new)
    except ReadFailure as failure:
        if failure.kind == "unknown_word" and failure.close is None:
            _refuse_unknown_colour(text.strip(), failure.words, known_concepts)
        message = str(failure)
        if suggest and failure.close is not None:
            message += _suggestion(text.strip(), failure.close[0], failure.close[1], known_concepts)
        elif suggest and failure.kind == "unknown_word":
            message += _dropped(text.strip(), failure.words, known_concepts)
        raise InstructionError(message, failure.kind) from None
    sketch = Sketch(plain.concept, plain.sizes, plain.kind.color or ANY, plain.kind.shape or ANY)
    constraints = _fill_rest(list(plain.constraints), text.strip())
    return checked_reading(text, sketch, constraints, ignored=plain.ignored, name_words=plain.name_words)


# words a colour word follows ("are teal", "in teal", "all teal", "coloured teal")
_COLOUR_LEADS = frozenset(
    "is are be in all of coloured colored painted colour color only just and or".split()
)


def _refuse_unknown_colour(text: str, words: Sequence[str], known: Sequence[str]) -> None:
    """'... exactly 2 blocks are teal': a lone word not understood that reads where a colour
    would (the text reads with a known colour in its place) is refused as an unknown colour word;
    a verb's form ("must be frobnicated", "wobbling") is no colour word."""
    unknown = [w for w in words if w.isalpha() and w not in RESERVED and w not in GLUE]
    unknown = [w for w in unknown if not (len(w) > 4 and w.endswith(("ed", "ing", "ly")))]
    if len(unknown) != 1:
        return
    toks = tokens_of(text)
    at = toks.index(unknown[0]) if unknown[0] in toks else -1
    before = toks[at - 1] if at > 0 else ""
    after = toks[at + 1] if 0 <= at < len(toks) - 1 else ""
    if before not in _COLOUR_LEADS and after not in ANY_SHAPE_WORDS and (after,) not in SHAPE_WORDS:
        return  # not where a colour word stands ("where the blocks cross")
    fixed = re.sub(rf"(?i)\b{re.escape(unknown[0])}\b", KNOWN_COLOURS[0], text, count=1)
    try:
        read_plain(fixed, _known(known), True)
    except ReadFailure:
        return
    raise InstructionError(
        f'unknown colour word "{unknown[0]}" in "{text}" (known colours: {", ".join(KNOWN_COLOURS)})'
    )


def checked_reading(
    text: str,
    sketch: Sketch,
    constraints: list[Constraint],
    reader: str = "grammar",
    model: str = "",
    ignored: tuple[str, ...] = (),
    name_words: tuple[str, ...] = (),
) -> Reading:
    """The Reading of a sketch and constraints, whatever read them: every colour word must be known,
    and the size must be said (or come from a total or the scene); InstructionError otherwise.

    reader: the name of what read the instruction ("grammar", "llm"); model: the LLM's name, if any.
    """
    _check_colours(sketch, constraints, text.strip())
    reading = Reading(
        text.strip(), sketch, tuple(dict.fromkeys(constraints)), reader, model, ignored, name_words
    )
    if not sketch.sizes and not any(isinstance(c, SIZE_CONSTRAINTS) for c in constraints):
        raise InstructionError(
            f'no size in "{text.strip()}" for the {sketch.concept.replace("_", " ")}: say e.g. "of size 4", '
            f'"of total 6 blocks" or "as tall as the existing tower of white dice"; '
            f"did you mean: {_canonical(reading, (3,))}?",
            "no_size",
        )
    return reading
