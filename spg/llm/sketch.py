"""Sketch with an LLM: instruction -> task sketch (the constraint reading of `spg do`: spg.llm.reading).

The answer is one call such as ``staircase(steps=4, objects=filter('cyan', 'lego'))``; it is
validated by spg.lang's call parser (never evaluated), then read into a Sketch.
"""

from __future__ import annotations

import re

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
