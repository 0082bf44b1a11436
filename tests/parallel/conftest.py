"""Ray (the optional extra `spg[ray]`): skipped locally without it, a failure in CI (CI=true).

`make test` installs '.[test,dev]', which has Ray, so in CI the Ray tests always run.
"""

from __future__ import annotations

import importlib
import os
from types import ModuleType

import pytest


def need_ray() -> ModuleType:
    """The ray module; skip without it, fail when CI=true (like the browser and replay tests)."""
    try:
        return importlib.import_module("ray")
    except ImportError:
        reason = "ray (the optional extra: pip install 'spg[ray]') is not installed"
        if os.environ.get("CI") == "true":
            pytest.fail(f"{reason}; CI=true: the Ray tests must run")
        pytest.skip(reason)
