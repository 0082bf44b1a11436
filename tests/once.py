"""Expensive session fixtures made once per test run, whatever the number of xdist workers.

pytest-xdist's recipe ("Making session-scoped fixtures execute only once"): the first worker to
need a result makes it into a folder of the run's shared temporary directory under a file lock;
every worker (that one included) then reads it back from there, so all see the same thing.
Without xdist the result is made in this process's temporary directory.
"""

from __future__ import annotations

import dataclasses
import json
import os
from collections.abc import Callable
from pathlib import Path
from typing import Any, TypeVar

import pytest
from filelock import FileLock
from pydantic import TypeAdapter

T = TypeVar("T")


def once_per_run(
    tmp_path_factory: pytest.TempPathFactory,
    name: str,
    make: Callable[[Path], None],
    load: Callable[[Path], T],
) -> T:
    """`make(folder)` writes the result into folder once per run; `load(folder)` reads it."""
    base = tmp_path_factory.getbasetemp()
    # an xdist worker's base is <the run's folder>/popen-gwN: that run folder is shared by its workers
    root = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    # mutation testing runs the tests once per mutant: SPG_TESTS_ONCE_DIR keeps these results across
    # those runs (made by the first, unmutated run; tools/mutate.py sets it)
    kept = os.environ.get("SPG_TESTS_ONCE_DIR")
    if kept:
        root = Path(kept)
        root.mkdir(parents=True, exist_ok=True)
    folder = root / f"once-{name}"
    with FileLock(str(root / f"once-{name}.lock")):
        if not (folder / ".done").exists():
            folder.mkdir(exist_ok=True)
            make(folder)
            (folder / ".done").touch()
    return load(folder)


def write_dataclass(obj: Any, path: Path) -> None:
    """A dataclass (nested ones included) as JSON."""
    path.write_text(json.dumps(dataclasses.asdict(obj)))


def read_dataclass(cls: type[T], path: Path) -> T:
    """The dataclass written by write_dataclass, validated back into its type."""
    return TypeAdapter(cls).validate_json(path.read_text())
