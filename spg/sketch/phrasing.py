"""Natural-language instructions for tasks (the inverse of the sketch parser)."""
from __future__ import annotations

import numpy as np

from spg.demos.types import TaskSpec

_TEMPLATES = (
    "build a {concept} of size {size} using {color} {shapes}",
    "construct a {concept} of {color} {shapes} of size {size}",
    "make a {concept} with {size} {color} {shapes}",
)


def instruction_for(task: TaskSpec, rng: np.random.Generator | None = None) -> str:
    """A natural instruction that the sketch parser maps back to `task`."""
    template = _TEMPLATES[0] if rng is None else _TEMPLATES[int(rng.integers(len(_TEMPLATES)))]
    shapes = {"cube": "cubes", "dice": "dice", "lego": "lego blocks"}.get(task.shape, task.shape + "s")
    return template.format(concept=task.concept.replace("_", " "), size=task.sizes[0], color=task.color, shapes=shapes)
