"""Sketch with an LLM: instruction -> task sketch (the constraint reading of `spg do`: spg.llm.reading).

The answer is one call such as ``staircase(steps=4, objects=filter('cyan', 'lego'))``; it is
validated by spg.lang's call parser (never evaluated), then read into a Sketch.
"""

from __future__ import annotations

import ast
import re
from typing import Callable

from spg.demos.episode import task_of_call
from spg.lang import ProgramError, parse_call
from spg.lang.program import program_name
from spg.llm.answers import code_of
from spg.llm.client import ChatClient
from spg.llm.prompts import sketch_messages
from spg.sketch.types import ANY, Sketch, SketchError
from spg.world.config import COLORS, HELD_OUT_COLORS, SHAPES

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
    refused = f"the LLM's sketch of {instruction!r} was refused"
    node = call.node
    if not any(_is_int(a) for a in [*node.args, *(k.value for k in node.keywords)]):
        raise SketchError(f"{refused}: {text[:120]!r} gives no integer size")
    if any(n < 1 for n in task.sizes):
        raise SketchError(f"{refused}: sizes must be 1 or more, got {list(task.sizes)}")
    if task.color not in (ANY, *COLORS, *HELD_OUT_COLORS):
        raise SketchError(f"{refused}: unknown colour {task.color!r}")
    if task.shape not in (ANY, *SHAPES):
        raise SketchError(f"{refused}: unknown shape {task.shape!r} (shapes: {', '.join(SHAPES)})")
    return Sketch(task.concept, task.sizes, task.color, task.shape)


def _is_int(node: ast.expr) -> bool:
    """An integer literal (negative ones too: they are refused by the size check)."""
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        node = node.operand
    return isinstance(node, ast.Constant) and isinstance(node.value, int) and not isinstance(node.value, bool)


def sketcher(client: ChatClient) -> Callable[[str], Sketch]:
    """`llm_sketch` bound to a client (the Sketch step of `spg learn --llm-url`)."""
    return lambda instruction: llm_sketch(client, instruction)
