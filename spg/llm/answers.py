"""Reading an LLM's answer as data: the code it contains, validated by spg.lang (never executed here)."""

from __future__ import annotations

import re
from typing import Mapping

from spg.lang import ConceptDef, ProgramError, parse_program

_FENCE = re.compile(r"```[ \t]*(?:python|py|json)?[ \t]*\n(.*?)```", re.DOTALL | re.IGNORECASE)


def code_of(answer: str) -> str:
    """The first fenced code block of an answer, else the answer itself, stripped."""
    m = _FENCE.search(answer)
    return (m.group(1) if m else answer).strip()


def check_program(source: str, name: str, library: Mapping[str, ConceptDef]) -> tuple[ConceptDef | None, str]:
    """(the concept, "") when `source` defines exactly `name` in our language; else (None, why not)."""
    try:
        defs = parse_program(source, source="<llm answer>", known_concepts=set(library) - {name})
    except ProgramError as err:
        return None, str(err)
    if len(defs) != 1 or defs[0].name != name:
        got = ", ".join(d.name for d in defs) or "nothing"
        return None, f"expected one function {name!r}, the answer defines {got}"
    return defs[0], ""
