"""The tiny grounding network's recipe (three colours, every block a die); the network itself is the
session fixture `tiny_grounder` of tests/conftest.py, trained once per test run."""

from __future__ import annotations

from spg.perception.scenes import SceneRecipe
from tests.cli.conftest import spg  # noqa: F401  (the `spg` entry-point fixture)

TINY_COLORS = ("red", "blue", "green")
TINY_SHAPES = ("dice",)  # shapes need the full training (benchmarks); the tests check the pipeline
TINY_RECIPE = SceneRecipe(min_blocks=8, max_blocks=16, colors=TINY_COLORS, shapes=TINY_SHAPES)
