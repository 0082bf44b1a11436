"""The planner's view of an instruction: which library concept and size it names, if any."""

from __future__ import annotations

from typing import Sequence

from spg.sketch.parser import parse_instruction
from spg.sketch.types import SketchError


def sketch_instruction(text: str, concepts: Sequence[str]) -> tuple[str, int] | None:
    """(concept, first size) when the instruction parses and names a library concept, else None."""
    try:
        sketch = parse_instruction(text)
    except SketchError:
        return None
    if sketch.concept not in concepts or not sketch.sizes:
        return None
    return sketch.concept, sketch.sizes[0]
