"""Perception for the commands: the grounding network from the neural folder, the demo reader."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from spg.ground.demonstration import Demonstration
from spg.neural.planner_modules import default_dir
from spg.perception.demos import demo_loader
from spg.perception.grounding_net import Grounder
from spg.perception.models import DEFAULT_GROUNDER, GROUNDERS


def grounder_from(directory: Path | None, log: Callable[[str], None]) -> Callable[[], Grounder]:
    """A provider of the grounding network of `directory` (default $SPG_NEURAL_DIR or .spg/neural)."""
    return lambda: GROUNDERS.get(DEFAULT_GROUNDER).ensure(directory or default_dir(), log)


def demo_reader(directory: Path | None, log: Callable[[str], None]) -> Callable[[Path], Demonstration]:
    """Reads either kind of demonstration file; images-only ones through detection and grounding."""
    return demo_loader(grounder_from(directory, log))
