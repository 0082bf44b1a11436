"""Expensive runs shared by the whole session (each done once per test run, read by several test
modules, whatever the number of xdist workers: tests/once.py)."""

from collections.abc import Callable
from pathlib import Path

import pytest

from spg.library.curriculum import CurriculumReport, run_curriculum
from spg.neural.train import PretrainReport, pretrain
from spg.perception.grounding_data import render_crops
from spg.perception.grounding_net import Grounder
from spg.perception.grounding_train import (
    CHECKPOINT_FILE,
    GroundingReport,
    GroundingTrainConfig,
    fit_grounder,
    load_grounder,
    save_grounder,
)
from tests.library.conftest import write_lattice_dataset
from tests.neural.conftest import SMALL
from tests.once import once_per_run, read_dataclass, write_dataclass
from tests.perception.conftest import TINY_COLORS, TINY_RECIPE, TINY_SHAPES

# Defined here, once: a fixture imported into two conftest files is two fixtures, each run once.


@pytest.fixture(scope="session")
def lattice_datasets(tmp_path_factory) -> Path:
    """Dataset I and II folders of exact (lattice) demonstrations, seed 0 (read, never written)."""

    def make(root: Path) -> None:
        write_lattice_dataset(root, "I")
        write_lattice_dataset(root, "II")

    return once_per_run(tmp_path_factory, "datasets", make, lambda root: root)


@pytest.fixture(scope="session")
def curricula(lattice_datasets, tmp_path_factory) -> Callable[[str], tuple[CurriculumReport, Path]]:
    """The analytic curriculum of a dataset learned from `lattice_datasets`, once per run.

    Returns (report, library path); the library file is read, never written, by the tests.
    """

    def get(dataset: str) -> tuple[CurriculumReport, Path]:
        def make(folder: Path) -> None:
            report = run_curriculum(lattice_datasets, dataset, folder / f"lib_{dataset}.json")
            write_dataclass(report, folder / "report.json")

        def load(folder: Path) -> tuple[CurriculumReport, Path]:
            return read_dataclass(CurriculumReport, folder / "report.json"), folder / f"lib_{dataset}.json"

        return once_per_run(tmp_path_factory, f"curriculum_{dataset}", make, load)

    return get


@pytest.fixture(scope="session")
def tiny_grounder(tmp_path_factory) -> tuple[Grounder, GroundingReport]:
    """A tiny grounding network trained from scratch on renders (tests.perception.conftest's recipe)."""

    def make(folder: Path) -> None:
        data = render_crops(range(50), recipe=TINY_RECIPE)
        config = GroundingTrainConfig(epochs=40, lr=5e-3, colors=TINY_COLORS, shapes=TINY_SHAPES)
        model, report = fit_grounder(data, config)
        save_grounder(model, folder, report)
        write_dataclass(report, folder / "report.json")

    def load(folder: Path) -> tuple[Grounder, GroundingReport]:
        return load_grounder(folder / CHECKPOINT_FILE), read_dataclass(
            GroundingReport, folder / "report.json"
        )

    return once_per_run(tmp_path_factory, "tiny_grounder", make, load)


@pytest.fixture(scope="session")
def small_run(tmp_path_factory) -> tuple[Path, PretrainReport]:
    """Checkpoint directory and report of the small pre-training run (tests.neural.conftest.SMALL)."""

    def make(folder: Path) -> None:
        write_dataclass(pretrain(folder / "ckpt", SMALL, progress=False), folder / "report.json")

    def load(folder: Path) -> tuple[Path, PretrainReport]:
        return folder / "ckpt", read_dataclass(PretrainReport, folder / "report.json")

    return once_per_run(tmp_path_factory, "small_run", make, load)


# Tests that use these session fixtures run first, in this order. pytest-xdist's worksteal
# scheduler hands each worker a contiguous share of the list and steals from the end of a
# share, so the first worker makes each fixture once and the other never waits on its lock.
MADE_ONCE_FIRST = ("tiny_grounder", "small_run", "curricula")


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    """Put the tests of MADE_ONCE_FIRST's fixtures first, by fixture, keeping the order otherwise."""

    def rank(item: pytest.Item) -> int:
        used = getattr(item, "fixturenames", ())
        return next((k for k, f in enumerate(MADE_ONCE_FIRST) if f in used), len(MADE_ONCE_FIRST))

    items[:] = sorted(items, key=rank)  # stable: each rank keeps the collected order
