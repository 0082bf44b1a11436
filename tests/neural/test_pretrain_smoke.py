"""Small-corpus training: the learned modules beat trivial baselines by a clear margin."""

from __future__ import annotations

import numpy as np
import pytest

from spg.core.types import Box, Direction, KeepAtHead, MoveHead
from spg.neural.adapters import (
    AnalyticHeadMover,
    AnalyticOnTable,
    NeuralFreeSpaceSampler,
    NeuralHeadMover,
    NeuralOnTable,
    NeuralPolicy,
)
from spg.neural.checkpoints import FILES, load_modules
from spg.world.geometry import Camera


def test_move_head_beats_identity(small_run):
    _, report = small_run
    s = report.simulator
    assert s.mean_iou > s.identity_mean_iou + 0.4
    assert s.mean_iou > 0.8 and s.share_iou_90 > 0.4


def test_policy_beats_chance(small_run):
    _, report = small_run
    p = report.policy
    assert p.step_accuracy > max(p.majority_baseline, 1 / 6) + 0.3
    assert p.random_adjacent_accuracy > 0.6


def test_classifier_and_vae_are_sane(small_run):
    _, report = small_run
    assert report.classifier.accuracy > 0.8
    v = report.vae
    # a sample both free and on the table is counted in each share (so the metric is consistent)
    assert v.share_free_on_table <= min(v.share_free, v.share_on_table) and v.n_samples > 0


def test_report_lists_checkpoints_and_renders(small_run):
    out, report = small_run
    assert sorted(p.rsplit("/", 1)[-1] for p in report.checkpoints) == sorted(FILES.values())
    text = str(report)
    assert "move_head" in text and "pi_neural" in text and report.total_seconds > 0


def test_adapters_act_like_their_analytic_counterparts(small_run):
    """The neural move_head, pi_neural, on-table classifier and free-space sampler, on clear cases."""
    out, _ = small_run
    modules = load_modules(out)
    mover, policy = NeuralHeadMover.from_modules(modules), NeuralPolicy.from_modules(modules)
    world = modules.world
    cam = Camera(world.camera)
    head = (0.1, 0.05, world.block_z)
    exact = AnalyticHeadMover(world.edge)
    for d in Direction:
        got = mover.move(head, d)
        assert np.linalg.norm(np.subtract(got, exact.move(head, d))) < 0.5 * world.edge
    box = cam.box_of_block(head, world.edge)
    # pi_neural keeps when the head box is the next box, else moves towards the next box
    assert policy.propose(box, box) == KeepAtHead()
    for d in Direction:
        assert policy.propose(box, cam.box_of_block(exact.move(head, d), world.edge)) == MoveHead(d)
    above = cam.box_of_block(exact.move(head, Direction.TOP), world.edge)
    for on_table in (AnalyticOnTable(world), NeuralOnTable.from_modules(modules)):
        assert [on_table.is_on_table(b) for b in (box, above)] == [True, False]
    sampler = NeuralFreeSpaceSampler.from_modules(modules, check_table=False)
    rng = np.random.default_rng(0)
    placed = [p for p in (sampler.sample_position([box], rng) for _ in range(10)) if p is not None]
    assert placed and all(p[2] == pytest.approx(world.block_z) for p in placed)


def test_checkpoint_round_trip_gives_identical_predictions(small_run):
    out, _ = small_run
    a, b = load_modules(out), load_modules(out)
    box = Box(0.48, 0.47, 0.51, 0.52, 1.7)
    pa, pb = NeuralPolicy(a.reactive_policy), NeuralPolicy(b.reactive_policy)
    assert pa.probabilities(box, box) == pb.probabilities(box, box)
    ma, mb = NeuralHeadMover(a.action_simulator, a.world), NeuralHeadMover(b.action_simulator, b.world)
    assert ma.move_box(box, Direction.RIGHT) == mb.move_box(box, Direction.RIGHT)
    assert a.metrics["action_simulator"]["n_test"] > 0


def test_training_is_deterministic(tmp_path):
    from spg.neural.corpus import CorpusConfig
    from spg.neural.fitting import FitConfig
    from spg.neural.train import PretrainConfig, pretrain

    one = FitConfig(epochs=1, batch_size=128, lr=1e-3)
    cfg = PretrainConfig(
        corpus=CorpusConfig(n_demos=40, seed=1),
        threads=1,
        simulator=one,
        policy=one,
        classifier=one,
        vae=one,
        vae_samples_per_scene=2,
    )
    a = pretrain(tmp_path / "a", cfg, progress=False)
    b = pretrain(tmp_path / "b", cfg, progress=False)
    assert (a.simulator, a.policy, a.classifier, a.vae) == (b.simulator, b.policy, b.classifier, b.vae)
