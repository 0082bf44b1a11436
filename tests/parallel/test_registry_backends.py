"""Every registered parallel back-end runs six seeded draws on two workers and gives back exactly
what one process gives, in item order (ray: a local Ray, when the optional extra is installed).

A back-end registered in spg.parallel.runner.BACKENDS is run here without a test of its own.
"""

from __future__ import annotations

import importlib.util

import pytest

from spg.parallel import BACKENDS, ParallelConfig, run_all
from tests.parallel.draws import draw


@pytest.mark.parametrize("name", BACKENDS.names())
def test_every_backend_gives_the_serial_results(name):
    if importlib.util.find_spec(name) is None and name == "ray":
        pytest.skip("ray (the optional extra) is not installed")
    items = list(range(6))
    assert run_all(draw, items, ParallelConfig(workers=2, backend=name)) == [draw(i) for i in items]
