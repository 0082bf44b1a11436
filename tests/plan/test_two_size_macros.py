"""Concepts with two size arguments are macros: the planner picks both sizes, later concepts reuse them."""

from __future__ import annotations

import numpy as np

from spg.concepts import paper_concepts
from spg.core.types import MakeConcept
from spg.demos.synthetic import lattice_demo
from spg.generalize import program_accuracy
from spg.ground.demonstration import TaskSpec
from spg.lang import parse_program
from spg.library.learner import LearnConfig, learn_concept
from spg.library.store import Library, LibraryEntry
from spg.plan.api import PlanConfig, plan_demonstration
from spg.plan.macros import MacroTable

SLABS = """
def slab(width, depth, objects):
    for i in range(depth):
        row(width, objects)
        move_head('back')


def terrace(n, objects):
    for i in range(n):
        slab(n, n - i, objects)
        move_head('top')
"""


def _truth() -> dict:
    gt = paper_concepts()
    return {**gt, **{d.name: d for d in parse_program(SLABS, known_concepts=gt)}}


def test_the_macro_table_covers_both_sizes() -> None:
    truth = _truth()
    table = MacroTable({n: truth[n] for n in ("row", "slab")}, 0.05)
    assert "slab" in table.names and table.arity("slab") == 2
    grid = dict(table.sized_grid("slab", 6))
    assert set(grid) == {(w, d) for w in range(1, 7) for d in range(1, 7) if w * d <= 6}
    assert grid[(3, 2)] == ((0, 0, 0), (1, 0, 0), (2, 0, 0), (0, 1, 0), (1, 1, 0), (2, 1, 0))


def test_the_planner_explains_a_terrace_with_slab_macros() -> None:
    truth = _truth()
    demo = lattice_demo(truth, TaskSpec("terrace", (3,), "red", "cube"), np.random.default_rng(1))
    lib = {n: truth[n] for n in ("row", "slab")}
    result = plan_demonstration(demo, lib, PlanConfig(expansions=2000))
    assert result.explained, result.verdict
    macros = [a for a in result.best.actions if isinstance(a, MakeConcept)]
    assert [m.args for m in macros] == [(3, 3), (3, 2), (3, 1)] and {m.concept for m in macros} == {"slab"}
    assert str(macros[0]) == "slab(3, 3, objects)"


def test_a_learned_slab_is_reused_by_a_stack_of_slabs() -> None:
    truth = _truth()
    rng = np.random.default_rng(0)
    lib = Library((LibraryEntry(truth["row"]),))
    slab_demos = [
        lattice_demo(truth, TaskSpec("slab", s, "red", "cube"), rng) for s in [(3, 2), (4, 3), (2, 4)]
    ]
    slab = learn_concept(slab_demos, lib, LearnConfig()).entry
    lib = lib.with_entry(slab)
    acc = program_accuracy(slab.concept, lib.concepts(), truth["slab"], truth, sizes=range(1, 7), seeds=(0,))
    assert acc.accuracy == 1.0, slab.concept.source
    demos = [lattice_demo(truth, TaskSpec("terrace", (n,), "red", "cube"), rng) for n in (2, 3, 4)]
    terrace = learn_concept(demos, lib, LearnConfig()).entry
    assert terrace.concept.calls() == {"slab"}, terrace.concept.source
    acc = program_accuracy(
        terrace.concept, lib.concepts(), truth["terrace"], truth, sizes=range(1, 7), seeds=(0,)
    )
    assert acc.accuracy == 1.0, terrace.concept.source
