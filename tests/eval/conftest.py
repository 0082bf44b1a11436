"""Shared fixtures of the evaluation tests: reference libraries and one small evaluation."""

from __future__ import annotations

import pytest

from spg.eval.evaluate import evaluate
from spg.eval.reference import paper_library
from spg.eval.results import EvalConfig, EvalReport
from spg.library import Library

SMALL = ("row", "tower", "staircase", "diagonal_45")


@pytest.fixture(scope="session")
def paper_libs() -> dict[str, Library]:
    """The paper's programs named for Dataset I and for Dataset II."""
    return {"I": paper_library("I"), "II": paper_library("II")}


@pytest.fixture(scope="session")
def small_report(paper_libs) -> EvalReport:
    """The paper's programs evaluated as a learned library: 4 concepts, all datasets, lattice."""
    cfg = EvalConfig(physics=False, per_size=1, concepts=SMALL)
    return evaluate(paper_libs, ("I", "II", "III"), cfg, progress=False)
