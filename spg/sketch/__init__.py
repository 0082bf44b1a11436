"""Sketch: instruction -> task sketch (concept name, size arguments, object filter).

The parser (lark) and the phrasing are imported when first used, so importing the sketch types
stays cheap.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

from spg.sketch.types import ANY, Sketch, SketchError

if TYPE_CHECKING:
    from spg.sketch.parser import parse_instruction
    from spg.sketch.phrasing import instruction_for

__all__ = ["ANY", "Sketch", "SketchError", "instruction_for", "parse_instruction"]


def __getattr__(name: str) -> Any:
    if name == "parse_instruction":
        from spg.sketch.parser import parse_instruction

        return parse_instruction
    if name == "instruction_for":
        from spg.sketch.phrasing import instruction_for

        return instruction_for
    raise AttributeError(name)
