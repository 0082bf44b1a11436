"""Sketch with an LLM: instruction -> task sketch, and the constraint reading for `spg do`.

The answer is one call such as ``staircase(steps=4, objects=filter('cyan', 'lego'))``; it is
validated by spg.lang's call parser (never evaluated), then read into a Sketch.
"""

from __future__ import annotations

import json
import re
from dataclasses import dataclass

from spg.lang import ProgramError, parse_call
from spg.lang.program import program_name
from spg.llm.answers import code_of
from spg.llm.client import ChatClient
from spg.llm.prompts import sketch_messages
from spg.sketch.types import Sketch, SketchError
from spg.world.episode import task_of_call

_NAME = re.compile(r"\s*([A-Za-z_][A-Za-z0-9_]*)\s*\(")


def llm_sketch(client: ChatClient, instruction: str) -> Sketch:
    """The task sketch the LLM reads from `instruction`; SketchError when the answer is not one call."""
    answer = code_of(client.complete(sketch_messages(instruction))).splitlines()
    text = next((line.strip() for line in answer if line.strip() and not line.strip().startswith("#")), "")
    m = _NAME.match(text)
    if m is None:
        raise SketchError(f"the LLM's sketch of {instruction!r} is not a call: {text[:120]!r}")
    name = program_name(m.group(1).lower())
    try:
        call = parse_call(text.replace(m.group(1), name, 1), {name})
    except ProgramError as err:
        raise SketchError(f"the LLM's sketch of {instruction!r} was refused: {err}") from None
    task = task_of_call(call)
    return Sketch(task.concept, task.sizes, task.color, task.shape)


@dataclass(frozen=True)
class ConstraintReading:
    """An instruction split by the LLM: the structure to build and each constraint sentence."""

    structure: str
    constraints: tuple[str, ...]


CONSTRAINT_PROMPT = (
    "Split the instruction into the structure to build and the constraints on it. Answer with JSON only: "
    '{"structure": "<the build instruction without constraints>", "constraints": ["<one constraint '
    'per item>", ...]}.\nInstruction: '
)


def read_constraints(client: ChatClient, instruction: str) -> ConstraintReading:
    """The LLM's reading of an instruction with constraints (JSON data, checked field by field).

    Meant for `spg do` (which encodes each constraint sentence for Z3); not yet wired into it.
    """
    raw = code_of(client.complete([{"role": "user", "content": CONSTRAINT_PROMPT + instruction}]))
    try:
        data = json.loads(raw)
    except ValueError:
        raise SketchError(f"the LLM's constraint reading is not JSON: {raw[:120]!r}") from None
    if not isinstance(data, dict) or not isinstance(data.get("structure"), str):
        raise SketchError("the LLM's constraint reading lacks the text field 'structure'")
    items = data.get("constraints", [])
    if not isinstance(items, list) or not all(isinstance(c, str) for c in items):
        raise SketchError("the LLM's constraint reading: field 'constraints' must be a list of texts")
    return ConstraintReading(data["structure"].strip(), tuple(c.strip() for c in items if c.strip()))
