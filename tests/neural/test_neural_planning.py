"""The planner with the neural move_head and pi_neural learns the same programs as with analytic ones."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from spg.concepts import CURRICULUM, paper_concepts
from spg.core.movers import HeadMover, PolicyAction, PrimitivePolicy
from spg.core.types import Box, Direction, Vec3
from spg.generalize import program_accuracy
from spg.library import load_library
from spg.library.curriculum import CurriculumConfig, run_curriculum
from spg.library.learner import LearnConfig
from spg.neural.adapters import NeuralHeadMover, NeuralPolicy
from spg.neural.checkpoints import load_modules
from spg.neural.planner_modules import ensure_modules, planner_parts
from spg.plan.api import PlanConfig
from tests.neural.conftest import SMALL

# Retraining is what is checked, not what it learns: the smallest run that trains every module.
TINY = replace(
    SMALL,
    corpus=replace(SMALL.corpus, n_demos=60),
    hidden_size=32,
    simulator=replace(SMALL.simulator, epochs=1),
    policy=replace(SMALL.policy, epochs=1),
    classifier=replace(SMALL.classifier, epochs=1),
    vae=replace(SMALL.vae, epochs=1),
)


def _accuracies(lib_path: Path) -> dict[str, float]:
    gt, lib = paper_concepts(), load_library(lib_path)
    learned = lib.concepts()
    return {
        n: program_accuracy(learned[n], learned, gt[n], gt, seeds=(0,)).accuracy if n in learned else 0.0
        for n in CURRICULUM
    }


class _Counted:
    """Counts the calls of a head mover's `move` or a policy's `propose` and passes them on."""

    def __init__(self, inner: HeadMover | PrimitivePolicy) -> None:
        self.inner, self.calls, self.name = inner, 0, getattr(inner, "name", "")

    def move(self, head: Vec3, direction: Direction) -> Vec3:
        self.calls += 1
        assert isinstance(self.inner, NeuralHeadMover)
        return self.inner.move(head, direction)

    def propose(self, head_box: Box, next_box: Box) -> PolicyAction:
        self.calls += 1
        assert isinstance(self.inner, NeuralPolicy)
        return self.inner.propose(head_box, next_box)


def test_neural_curriculum_matches_analytic(small_run, lattice_datasets, curricula, tmp_path):
    """Same accuracy with the neural parts, and the search did consult them (not the analytic defaults)."""
    ckpt, _ = small_run
    neural_mover, neural_policy = planner_parts(load_modules(ckpt))
    mover, policy = _Counted(neural_mover), _Counted(neural_policy)
    neural = CurriculumConfig(learn=LearnConfig(plan=PlanConfig(head_mover=mover, policy=policy)))
    run_curriculum(lattice_datasets, "I", tmp_path / "neural.json", neural)
    assert mover.calls > 0 and policy.calls > 0
    _, analytic = curricula("I")  # the same demonstrations, learned with the analytic parts
    acc_neural, acc_analytic = _accuracies(tmp_path / "neural.json"), _accuracies(analytic)
    assert acc_analytic == {n: 1.0 for n in CURRICULUM}
    assert acc_neural == acc_analytic


def test_corrupt_checkpoint_is_reported_and_retrained(small_run, tmp_path):
    ckpt, _ = small_run
    bad = tmp_path / "ckpt"
    bad.mkdir()
    for f in ckpt.iterdir():
        (bad / f.name).write_bytes(f.read_bytes())
    (bad / "reactive_policy.pt").write_bytes(b"not a checkpoint")
    messages: list[str] = []
    modules = ensure_modules(bad, log=messages.append, config=TINY, progress=False)
    assert "reactive_policy.pt" in messages[0] and "pre-training" in messages[0]
    assert modules.reactive_policy is not None
    load_modules(bad)  # the retrained set now loads cleanly
