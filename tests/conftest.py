"""Expensive runs shared by the whole session (each done once, read by several test modules)."""

from collections.abc import Callable
from pathlib import Path

import pytest

from spg.library.curriculum import CurriculumReport, run_curriculum
from spg.neural.train import PretrainReport, pretrain
from spg.perception.grounding import Grounder
from spg.perception.grounding_data import render_crops
from spg.perception.grounding_train import GroundingReport, GroundingTrainConfig, fit_grounder
from tests.library.conftest import write_lattice_dataset
from tests.neural.conftest import SMALL
from tests.perception.conftest import TINY_COLORS, TINY_RECIPE, TINY_SHAPES

# Defined here, once: a fixture imported into two conftest files is two fixtures, each run once.


@pytest.fixture(scope="session")
def lattice_datasets(tmp_path_factory):
    """Dataset I and II folders of exact (lattice) demonstrations, seed 0."""
    root = tmp_path_factory.mktemp("datasets")
    write_lattice_dataset(root, "I")
    write_lattice_dataset(root, "II")
    return root


@pytest.fixture(scope="session")
def curricula(lattice_datasets, tmp_path_factory) -> Callable[[str], tuple[CurriculumReport, Path]]:
    """The analytic curriculum of a dataset learned from `lattice_datasets`, once per session.

    Returns (report, library path); the library file is read, never written, by the tests.
    """
    done: dict[str, tuple[CurriculumReport, Path]] = {}

    def get(dataset: str) -> tuple[CurriculumReport, Path]:
        if dataset not in done:
            path = tmp_path_factory.mktemp(f"curriculum_{dataset}") / f"lib_{dataset}.json"
            done[dataset] = (run_curriculum(lattice_datasets, dataset, path), path)
        return done[dataset]

    return get


@pytest.fixture(scope="session")
def tiny_grounder() -> tuple[Grounder, GroundingReport]:
    """A tiny grounding network trained from scratch on renders (tests.perception.conftest's recipe)."""
    data = render_crops(range(50), recipe=TINY_RECIPE)
    return fit_grounder(
        data, GroundingTrainConfig(epochs=40, lr=5e-3, colors=TINY_COLORS, shapes=TINY_SHAPES)
    )


@pytest.fixture(scope="session")
def small_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, PretrainReport]:
    """Checkpoint directory and report of the small pre-training run (tests.neural.conftest.SMALL)."""
    out = tmp_path_factory.mktemp("neural") / "ckpt"
    return out, pretrain(out, SMALL, progress=False)
