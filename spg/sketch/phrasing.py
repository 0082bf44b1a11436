"""Natural-language instructions for tasks (the inverse of the sketch parser)."""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from spg.concepts import CURRICULUM
from spg.ground.demonstration import TaskSpec
from spg.sketch.types import ANY
from spg.sketch.words import COLOUR_ALIASES, CONCEPT_ALIASES, number_text


@dataclass(frozen=True)
class _Template:
    """An instruction pattern; `single` means it can only say one size argument."""

    text: str
    single: bool = False
    polite: bool = False


# {a}: article, {c}: concept, {n}: size(s), {f}: objects ("red cubes"), {p}: prefix object ("red cube").
_TEMPLATES: tuple[_Template, ...] = (
    _Template("build {a} {c} of size {n} using {f}"),
    _Template("construct {a} {c} with {f} of height {n}"),
    _Template("make {a} {c} of {n} {f}", single=True),
    _Template("could you please construct {a} {c} of height {n} out of the {f}", polite=True),
    _Template("build {a} {c} of {f} having {n} steps", single=True),
    _Template("please create {a} {c} using {f} that is {n} blocks tall", single=True),
    _Template("assemble {a} size {n} {c} from {f}"),
    _Template("i want you to make {a} {c} with a height of {n} made of {f}"),
    _Template("construct {a} {c} whose size is {n} with {f}"),
    _Template("can you build me {a} {c} of {f} with {n} levels", single=True, polite=True),
    _Template("{c} of size {n} made from {f}"),
    _Template("make {a} {p} {c} of size {n}"),
    _Template("form {a} {c} {n} blocks high using {f}", single=True),
    _Template("build {a} {c} of size {n} with {f} on the table"),
    _Template("construct {a} {c} of {f} with {n} layers", single=True),
)

_PLURALS = {
    "cube": ("cubes",),
    "dice": ("dice", "die"),
    "lego": ("legos", "lego blocks", "lego"),
    ANY: ("blocks", "objects"),
}
_SINGULARS = {"cube": ("cube",), "dice": ("die", "dice"), "lego": ("lego",), ANY: ("block",)}
_NAME = re.compile(r"[a-z0-9_]*[a-z][a-z0-9_]*")


def _pick(rng: np.random.Generator | None, options: tuple[str, ...]) -> str:
    """The first option without an rng, else a random one."""
    return options[0] if rng is None else options[int(rng.integers(len(options)))]


def concept_phrases(concept: str) -> tuple[str, ...]:
    """Ways of naming a concept that parse back to it (paper names get their spoken forms)."""
    if concept not in CURRICULUM:
        return (concept,)
    if concept == "x":
        return ("x", "x shape", "x shaped structure", "cross")
    if concept.startswith("diagonal_"):
        deg = concept.split("_")[1]
        return (
            f"diagonal {deg}",
            f"{deg} degree diagonal",
            f"diagonal at {deg} degrees",
            f"{deg}° diagonal",
            concept,
        )
    return (concept.replace("_", " "), concept)


def _check_words(task: TaskSpec) -> None:
    """Refuse names the grammar cannot give back (keywords, capitals, punctuation)."""
    from spg.sketch.parser import is_reserved  # the lark grammar, compiled when phrasing is checked

    for what, word in (("concept", task.concept), ("colour", task.color), ("shape", task.shape)):
        if not _NAME.fullmatch(word) or (what != "shape" and is_reserved(word)):
            raise ValueError(
                f"cannot phrase {what} {word!r}: not a lower-case name the sketch parser reads back"
            )
    if task.concept in CONCEPT_ALIASES or task.color in COLOUR_ALIASES:
        raise ValueError(
            f"cannot phrase {task.concept!r} in {task.color!r}: the parser reads it as a synonym"
        )
    if task.shape not in _PLURALS:
        raise ValueError(f"cannot phrase shape {task.shape!r}: expected one of {', '.join(_PLURALS)}")
    if not task.sizes or any(s < 1 for s in task.sizes):
        raise ValueError(f"cannot phrase sizes {task.sizes!r}: need at least one size, each at least 1")


def _number(n: int, rng: np.random.Generator | None) -> str:
    """Digits, or sometimes the number word."""
    return str(n) if rng is None or rng.random() < 0.5 else number_text(n)


def _objects(task: TaskSpec, table: dict[str, tuple[str, ...]], rng: np.random.Generator | None) -> str:
    """Colour and shape words, e.g. 'cyan lego blocks' or 'blocks'."""
    shape = _pick(rng, table[task.shape])
    return shape if task.color == ANY else f"{task.color} {shape}"


def instruction_for(task: TaskSpec, rng: np.random.Generator | None = None) -> str:
    """A natural instruction that the sketch parser maps back to `task`."""
    _check_words(task)
    usable = [t for t in _TEMPLATES if len(task.sizes) == 1 or not t.single]
    template = usable[0] if rng is None else usable[int(rng.integers(len(usable)))]
    concept = _pick(rng, concept_phrases(task.concept))
    sizes = " by ".join(_number(s, rng) for s in task.sizes)
    text = template.text.format(
        a="\0",
        c=concept,
        n=sizes,
        f=_objects(task, _PLURALS, rng),
        p=_objects(task, _SINGULARS, rng),
    )
    text = re.sub("\0 (.)", lambda m: ("an " if m.group(1) in "aeiox" else "a ") + m.group(1), text)
    text = re.sub(r"^i ", "I ", text)
    if rng is not None and rng.random() < 0.5:
        text = text[0].upper() + text[1:]
    if template.polite:
        return text + "?"
    return text + ("." if rng is not None and rng.random() < 0.3 else "")
