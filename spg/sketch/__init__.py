"""Sketch: instruction -> task sketch (concept name, size arguments, object filter)."""

from spg.sketch.parser import parse_instruction
from spg.sketch.phrasing import instruction_for
from spg.sketch.types import ANY, Sketch, SketchError

__all__ = ["ANY", "Sketch", "SketchError", "instruction_for", "parse_instruction"]
