"""The paper's three examples executed with PyBullet physics; every constraint re-checked on the result."""

import pytest

from spg.agent.agent import do_instruction
from tests.agent.conftest import PAPER_EXAMPLES


@pytest.mark.parametrize("text", PAPER_EXAMPLES)
def test_paper_example_stands_and_satisfies_its_constraints(text, concepts):
    out = do_instruction(text, concepts, seed=2, executor="teleport")
    assert out.ok, out.error
    assert out.execution.all_supported
    assert all(c.satisfied for c in out.checks), out.checks
    # every block came to rest at its slot's target in the simulator
    final = {o.id: o.pose.position for o in out.execution.final.objects}
    for slot in out.grounding.goal.slots:
        assert (
            max(abs(a - b) for a, b in zip(final[slot.object_id], slot.target))
            < 0.2 * out.grounding.goal.edge
        )
    # blocks not in the structure did not move
    used = {s.object_id for s in out.grounding.goal.slots}
    initial = {o.id: o.pose.position for o in out.execution.initial.objects}
    assert all(max(abs(a - b) for a, b in zip(initial[i], final[i])) < 1e-3 for i in initial if i not in used)
