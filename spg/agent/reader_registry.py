"""Instruction readers for `spg do`, by name: `grammar` (our lark grammars, the default) and the
ones other packages register (spg.llm.reading registers `llm`).

A reader turns the instruction's text into a Reading (typed sketch + constraints); whatever reads
it, the result is checked by `spg.agent.reading.checked_reading`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

from spg.agent.reading import Reading, read_instruction
from spg.core.registry import Registry


@dataclass(frozen=True)
class ReaderOptions:
    """What a reader's factory may be told: the LLM endpoint and model (None for `grammar`), the
    library's concept names, and whether a word close to a known concept may name a new one."""

    llm_url: str | None = None
    llm_model: str | None = None
    known_concepts: tuple[str, ...] = ()
    allow_new: bool = True


Reader = Callable[[str], Reading]
ReaderFactory = Callable[[ReaderOptions], Reader]
READERS: Registry[ReaderFactory] = Registry("instruction reader")


@READERS.register("grammar")
def grammar_reader(options: ReaderOptions) -> Reader:
    """The offline reader: everyday phrasings by word patterns, then the lark grammars."""
    return lambda text: read_instruction(text, options.known_concepts, options.allow_new)
