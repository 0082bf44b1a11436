"""Plans found on physics-recorded demonstrations (settled, slightly off-lattice boxes) are modular."""

import pytest

from spg.concepts import CURRICULUM
from spg.core.types import MakeConcept
from spg.demos.generate import generate_demonstration
from spg.ground.demonstration import TaskSpec
from spg.plan.api import PlanConfig, plan_demonstration

EXPECTED_MACROS = {
    "staircase": {"tower"},
    "pyramid": {"row"},
    "arch_bridge": {"staircase", "inverted_staircase"},
    "boundary": {"row", "column", "inverted_row", "inverted_column"},
    "x": {"diagonal_45", "diagonal_135", "diagonal_225", "diagonal_315"},
}


@pytest.mark.parametrize("concept", sorted(EXPECTED_MACROS))
def test_physics_demo_gets_a_full_modular_plan(concepts, concept):
    demo = generate_demonstration(concepts, TaskSpec(concept, (4,), "green", "lego"), seed=21, render=False)
    library = {n: concepts[n] for n in CURRICULUM[: CURRICULUM.index(concept)]}
    result = plan_demonstration(demo, library, PlanConfig())
    best = result.best
    assert result.explained and best.placements_matched == best.placements_expected == len(demo.keyframes) - 1
    used = {a.concept for a in best.actions if isinstance(a, MakeConcept)}
    assert used == EXPECTED_MACROS[concept], str(best)
