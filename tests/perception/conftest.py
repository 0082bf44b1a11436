"""A tiny grounding network trained from scratch in the session (three colours, every block a die)."""

from __future__ import annotations

import pytest

from spg.perception.grounding_data import render_crops
from spg.perception.grounding_train import GroundingTrainConfig, fit_grounder
from spg.perception.scenes import SceneRecipe

TINY_COLORS = ("red", "blue", "green")
TINY_SHAPES = ("dice",)  # shapes need the full training (benchmarks); the tests check the pipeline
TINY_RECIPE = SceneRecipe(min_blocks=8, max_blocks=16, colors=TINY_COLORS, shapes=TINY_SHAPES)


@pytest.fixture(scope="session")
def tiny_grounder():
    data = render_crops(range(50), recipe=TINY_RECIPE)
    model, report = fit_grounder(
        data, GroundingTrainConfig(epochs=40, lr=5e-3, colors=TINY_COLORS, shapes=TINY_SHAPES)
    )
    return model, report


from tests.cli.conftest import spg  # noqa: E402, F401  (the `spg` entry-point fixture)
