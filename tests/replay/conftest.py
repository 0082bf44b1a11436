"""The replay tests run the real `spg` entry point too (fixture shared with tests/cli)."""

from __future__ import annotations

import importlib
import os
from types import ModuleType

import pytest

from tests.cli.conftest import spg  # noqa: F401


def need(module: str) -> ModuleType:
    """Import the optional replay extra's `module`; skip locally without it, fail in CI (CI=true).

    `.ci/run` installs `spg[replay]`, so in CI these tests always run.
    """
    try:
        return importlib.import_module(module)
    except ImportError:
        reason = f"{module} is not installed (pip install 'spg[replay]')"
        if os.environ.get("CI") == "true":
            pytest.fail(f"{reason}; CI=true: the replay tests must run")
        pytest.skip(reason)
