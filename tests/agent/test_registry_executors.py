"""Every registered executor builds what `spg do` read: a tower of three, every check satisfied.

An executor registered in spg.agent.executors.EXECUTORS is run here without a test of its own.
"""

from __future__ import annotations

import pytest

from spg.agent.agent import do_instruction
from spg.agent.executors import EXECUTORS
from spg.world.config import WorldConfig

E = WorldConfig().edge


@pytest.mark.parametrize("name", EXECUTORS.names())
def test_every_executor_builds_a_tower(name, concepts):
    out = do_instruction("Construct a tower of 3 red blocks.", concepts, seed=3, executor=name)
    assert out.ok, out.error
    assert all(c.satisfied for c in out.checks)
    zs = sorted(p.final[2] for p in out.execution.placements)
    assert len(zs) == 3 and zs[-1] - zs[0] == pytest.approx(2 * E, abs=0.005)
