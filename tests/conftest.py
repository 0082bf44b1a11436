"""Expensive runs shared by the whole session (each done once, read by several test modules)."""

from collections.abc import Callable
from pathlib import Path

import pytest

from spg.library.curriculum import CurriculumReport, run_curriculum
from tests.library.conftest import write_lattice_dataset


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
