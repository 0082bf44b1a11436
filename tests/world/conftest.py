"""Shared fixtures of the world tests: one PyBullet tabletop reused across tests."""

from __future__ import annotations

from typing import Iterator

import pytest

from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv


@pytest.fixture(scope="module")
def env() -> Iterator[TabletopEnv]:
    """A tabletop environment (its own DIRECT client), closed after the module."""
    with TabletopEnv(WorldConfig()) as e:
        yield e
