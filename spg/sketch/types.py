"""The task sketch: a concept's signature instantiated from an instruction (paper: H_S)."""

from __future__ import annotations

from dataclasses import dataclass

from spg.core.errors import SpgError
from spg.ground.demonstration import TaskSpec

ANY = "any"


class SketchError(SpgError, ValueError):
    """An instruction could not be read as a task sketch; the message says what was missing."""


@dataclass(frozen=True)
class Sketch:
    """Concept name (snake_case), size argument(s) and object filter (colour, shape or 'any')."""

    concept: str
    sizes: tuple[int, ...]
    color: str = ANY
    shape: str = ANY

    def to_task(self) -> TaskSpec:
        """The sketch as the TaskSpec the rest of the pipeline consumes."""
        return TaskSpec(self.concept, self.sizes, self.color, self.shape)

    def call_text(self, program_name: str | None = None) -> str:
        """The sketch as a call, e.g. staircase(4, filter('cyan', 'lego'))."""
        return self.to_task().call_text(program_name)
