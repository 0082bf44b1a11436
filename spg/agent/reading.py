"""Reading an instruction: the build part (a task sketch) and its constraints, in canonical English.

The fast reader of everyday phrasings (spg.agent.plain_english: word patterns, one pass, no
parser) reads it first. What it cannot read, and has no close word for, is tried with the lark
grammars: the first sentence holds the build part ("construct a staircase of size 5"), read by
the sketch grammar (spg/sketch), and maybe constraint clauses after it, read by the constraint
grammar (constraints.lark); the split point is the earliest word from which the rest reads as
constraints while the words before it read as a build instruction. Further sentences are
constraint clauses. A refusal names the words and offers the closest reading it can build.
"""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING, Sequence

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
from spg.agent.plain_english import ReadFailure, close_word, read_plain
from spg.core.errors import BadInputError
from spg.sketch.types import ANY, Sketch, SketchError
from spg.sketch.words import NUMBER_WORDS, SHAPE_WORDS
from spg.world.config import COLORS, HELD_OUT_COLORS

if TYPE_CHECKING:
    from spg.agent.constraint_parser import Clause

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


_SENTENCE = re.compile(r"[.!?]+")


def _sentences(norm: str) -> list[str]:
    """Sentences of normalised text (without their final punctuation)."""
    return [s.strip() for s in _SENTENCE.split(norm) if s.strip()]


# Words a constraint clause can start with (the grammar's first words, colours, shapes, numbers):
# only there is a split tried, which keeps reading fast.
_OPENERS = (
    frozenset(
        "such so where with using use by of in make ensure given having made out from all every each any the a an "
        "no none alternating alternate alternately alternates exactly at not only total that which lying placed "
        "sitting being as equal color colour colors colours shape shapes".split()
    )
    | frozenset(KNOWN_COLOURS)
    | frozenset(SHAPE_WORDS)
    | frozenset(NUMBER_WORDS)
)


def _split_build(sentence: str, text: str) -> tuple[Sketch, list[Clause]]:
    """The build part and the constraint clauses of the first sentence."""
    from spg.agent.constraint_parser import ConstraintSyntaxError, parse_constraints
    from spg.sketch.parser import parse_instruction

    words = sentence.split()
    for i in range(1, len(words)):
        if words[i] not in _OPENERS and not words[i].isdigit():
            continue
        try:
            found = parse_constraints(" ".join(words[i:]))
        except ConstraintSyntaxError:
            continue
        try:
            return parse_instruction(" ".join(words[:i]), require_size=False), found
        except SketchError:
            continue
    try:
        return parse_instruction(sentence, require_size=False), []
    except SketchError as err:
        raise InstructionError(_not_understood(words, text, err)) from None


def _not_understood(words: list[str], text: str, err: SketchError) -> str:
    """Name the words after the longest prefix that reads as a build instruction."""
    from spg.sketch.parser import parse_instruction

    for i in range(len(words) - 1, 0, -1):
        try:
            parse_instruction(" ".join(words[:i]), require_size=False)
        except SketchError:
            continue
        return (
            f'cannot read "{text}": did not understand "{" ".join(words[i:])}" after "{" ".join(words[:i])}"'
        )
    return str(err)


def _clause(sentence: str, text: str) -> list[Clause]:
    """Constraints of one further sentence."""
    from spg.agent.constraint_parser import ConstraintSyntaxError, parse_constraints

    try:
        return parse_constraints(sentence)
    except ConstraintSyntaxError as err:
        before, after = sentence[: err.position].split(), sentence[err.position :].split()
        where = f' after "{" ".join(before[-4:])}"' if before else ""
        raise InstructionError(
            f'cannot read "{text}": did not understand "{" ".join(after) or sentence}"{where} '
            f'in the sentence "{sentence}"'
        ) from None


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


def _with_filter(sketch: Sketch, kind: Kind, text: str) -> Sketch:
    """The sketch with an object filter written after the constraints ("... using green blocks")."""
    color, shape = kind.color or ANY, kind.shape or ANY
    for mine, theirs in ((sketch.color, color), (sketch.shape, shape)):
        if mine != ANY and theirs != ANY and mine != theirs:
            raise InstructionError(f'cannot read "{text}": two different object filters ({mine}, {theirs})')
    return Sketch(
        sketch.concept,
        sketch.sizes,
        sketch.color if color == ANY else color,
        sketch.shape if shape == ANY else shape,
    )


def _read_with_grammars(text: str) -> Reading:
    """The lark grammars' reading (sketch grammar + constraint grammar)."""
    from spg.agent.constraint_parser import UsesBlocks
    from spg.sketch.parser import normalise_text

    norm = normalise_text(text)
    sentences = _sentences(norm)
    if not sentences:
        raise InstructionError("empty instruction", "nonsense")
    sketch, clauses = _split_build(sentences[0], text.strip())
    for s in sentences[1:]:
        clauses += _clause(s, text.strip())
    for use in (c for c in clauses if isinstance(c, UsesBlocks)):
        sketch = _with_filter(sketch, use.kind, text.strip())
    constraints = _fill_rest([c for c in clauses if not isinstance(c, UsesBlocks)], text.strip())
    return checked_reading(text, sketch, constraints)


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
            try:
                return _read_with_grammars(text)
            except InstructionError as err:
                if str(err).startswith("unknown colour word"):
                    raise
            except SketchError:
                pass
        message = str(failure)
        if suggest and failure.close is not None:
            message += _suggestion(text.strip(), failure.close[0], failure.close[1], known_concepts)
        elif suggest and failure.kind == "unknown_word":
            message += _dropped(text.strip(), failure.words, known_concepts)
        raise InstructionError(message, failure.kind) from None
    sketch = Sketch(plain.concept, plain.sizes, plain.kind.color or ANY, plain.kind.shape or ANY)
    constraints = _fill_rest(list(plain.constraints), text.strip())
    return checked_reading(text, sketch, constraints, ignored=plain.ignored, name_words=plain.name_words)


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
