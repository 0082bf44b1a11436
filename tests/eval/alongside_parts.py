"""Picklable stand-ins for the main job's baselines and report sections (run in another process)."""

from __future__ import annotations

import os
from pathlib import Path
from typing import Callable

from spg.eval.results import MeasuredBaseline
from spg.pipeline.report import ExtraSection


def writes_a_file(run_dir: Path, log: Callable[[str], None]) -> ExtraSection:
    """A section that writes into the run folder and says which process made it."""
    log("writing a.txt")
    (run_dir / "a.txt").write_text("a")
    return ExtraSection("A", f"made by process {os.getpid()}")


def makes_nothing(run_dir: Path, log: Callable[[str], None]) -> ExtraSection | None:
    """A section with nothing to show."""
    log("nothing to show")
    return None


def counts_demos(
    run_dir: Path, log: Callable[[str], None]
) -> tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]:
    """Baselines that read the run folder's data: no rows, a note with what they found."""
    log("scoring no baseline")
    return (), (f"{len(list((run_dir / 'data').glob('*')))} dataset folders",)


def ends_pre_training(run_dir: Path, log: Callable[[str], None]) -> ExtraSection:
    """A section during which pre-training ends: the main process makes the stop file."""
    (run_dir / "stop").touch()
    return ExtraSection("B", "the last one made alongside")
