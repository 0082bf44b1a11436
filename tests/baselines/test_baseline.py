"""The neural baseline: features, training, checkpoints, the +G plausibility check, evaluation rows."""

import numpy as np
import pytest
import torch

from spg.baselines.checkpoint import BaselineError, load_baseline, save_baseline
from spg.baselines.evaluate import BaselineEvalConfig, evaluate_baseline
from spg.baselines.features import demo_example
from spg.baselines.predict import plausibility
from spg.baselines.train import load_demos
from spg.eval.results import EvalConfig
from spg.eval.tables import paper_tables
from tests.baselines.conftest import CONCEPTS


def test_training_example_marks_the_structure_blocks(tiny_data):
    demos, _ = load_demos([tiny_data / "I" / "tower"])
    ex = demo_example(next(d for d in demos if "3" in d.instruction or "three" in d.instruction))
    assert ex.moved.sum() == 3
    z = np.sort(ex.targets[ex.moved][:, 2])
    assert np.allclose(np.diff(z), 1.0, atol=0.05)  # stacked: one edge apart
    assert np.allclose(ex.targets[~ex.moved], ex.positions[~ex.moved])
    slots = ex.slots()
    assert sorted(slots[ex.moved]) == [0, 1, 2] and set(slots[~ex.moved]) == {-1}
    by_slot = ex.targets[ex.moved][np.argsort(slots[ex.moved])]
    assert np.all(np.diff(by_slot[:, 2]) > 0.9)  # slots follow the placement order: bottom first


def test_training_batches_carry_the_placement_order_as_slots(tiny_data):
    import dataclasses

    from spg.baselines.batching import collate
    from spg.baselines.features import build_vocab

    demos, _ = load_demos([tiny_data / "I" / "staircase"])
    ex = demo_example(demos[-1])
    moved = np.flatnonzero(ex.moved)
    # a demonstration that placed its blocks in the reverse of scene order
    order = np.full(len(ex.ids), -1)
    order[moved] = np.arange(len(moved))[::-1]
    ex = dataclasses.replace(ex, order=order)
    b = collate([ex], build_vocab([ex.instruction]))
    assert list(b.rank[0, : len(ex.ids)].numpy()[moved]) == list(order[moved])
    # without a recorded order (prediction), the slots are the scene order
    plain = collate([dataclasses.replace(ex, order=None)], build_vocab([ex.instruction]))
    assert list(plain.rank[0, : len(ex.ids)].numpy()[moved]) == list(range(len(moved)))


def test_training_lowers_the_losses_and_records_its_data(tiny_model):
    t = tiny_model.training
    assert t["demonstrations"] == 3 * len(CONCEPTS) and t["examples"] == 9
    assert t["validation_split"] == 0 and t["training_split"] == 9  # under 10: no split
    assert t["steps"] == 2 * 150 and t["examples_seen"] == 2 * 150 * 8
    assert t["final_loss"]["select"] < 0.4  # BCE at chance is 0.69
    assert t["final_loss"]["denoise"] < 1.0  # epsilon MSE at chance is 1
    assert t["fit"]["training"]["n"] == 9 and 0.0 <= t["fit"]["training"]["iou"] <= 1.0
    assert [r["stopped_by"] for r in t["networks"].values()] == ["steps", "steps"]
    assert {m["concept"] for m in t["memory"]} == set(CONCEPTS)


def test_checkpoint_round_trip_and_bad_files(tiny_model, tmp_path):
    path = save_baseline(tiny_model, tmp_path / "m.pt")
    back = load_baseline(path)
    assert back.vocab == tiny_model.vocab and back.training["examples"] == tiny_model.training["examples"]
    for a, b in zip(back.denoiser.parameters(), tiny_model.denoiser.parameters()):
        assert torch.equal(a, b)  # bitwise: a saved and loaded copy, no arithmetic
    (tmp_path / "junk.pt").write_bytes(b"not a model")
    with pytest.raises(BaselineError, match="junk.pt: corrupt or unreadable"):
        load_baseline(tmp_path / "junk.pt")
    torch.save({"format": "spg-baseline-checkpoint", "version": 99}, tmp_path / "v.pt")
    with pytest.raises(BaselineError, match="field version: 99"):
        load_baseline(tmp_path / "v.pt")
    with pytest.raises(BaselineError, match="no such baseline model"):
        load_baseline(tmp_path / "missing.pt")


def test_plausibility_rejects_floating_and_overlapping_blocks():
    pos = np.array([[5.0, 5.0, 0.0], [6.0, 5.0, 0.0], [7.0, 5.0, 0.0]])
    moved = np.array([True, True, False])
    tower = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 1.0], [7.0, 5.0, 0.0]])
    floating = np.array([[0.0, 0.0, 0.0], [3.0, 0.0, 2.0], [7.0, 5.0, 0.0]])
    overlap = np.array([[0.0, 0.0, 0.0], [0.2, 0.0, 0.1], [7.0, 5.0, 0.0]])
    assert plausibility(pos, moved, tower, 0.0) == 1.0
    assert plausibility(pos, moved, floating, 0.0) == 0.5
    assert plausibility(pos, moved, overlap, 0.0) == 0.0


def test_evaluation_rows_beside_ours_in_the_tables(tiny_model):
    cfg = EvalConfig(physics=False, per_size=1, concepts=CONCEPTS, accuracy_sizes=(1, 2, 3))
    rows = evaluate_baseline(
        {"I": tiny_model, "III": tiny_model},
        ("I", "III"),
        cfg,
        BaselineEvalConfig(accuracy_seeds=(0,), early_exit=True),
    )
    assert [r.model for r in rows] == ["SD", "SD+G"]
    for r in rows:
        s = r.summary("I", "simple")
        assert s is not None and s.n_tasks == 2 * 3 and 0.0 <= s.iou.mean <= 1.0
        assert r.summary("III", "complex").n_tasks == 5
        assert all(t.execution == "lattice" for t in r.tasks)
    sdg = rows[1]
    # the perfect grounder moves exactly the gold structure's blocks
    for t in sdg.tasks:
        n = t.sizes[0]
        assert t.call == f"{n * (n + 1) // 2 if t.paper_concept == 'staircase' else n} blocks placed"
    from dataclasses import replace

    from spg.eval.results import EvalReport

    report = replace(EvalReport(cfg, ("I", "III"), (), (), (), False, 0.0), baselines=rows)
    t2 = paper_tables(report)[1]
    models = [r.model for r in t2.rows]
    assert models[:3] == ["SPG (ours, measured)", "SD (measured)", "SD+G (measured)"]
    assert t2.rows[2].source == "measured" and "SD+G" in models[3:]  # the paper's reported row stays
    data = report.to_json()
    assert {b["model"] for b in data["baselines"]} == {"SD", "SD+G"}
    shape = set(rows[0].summaries[0].to_json()) | {"model", "source", "accuracy_meaning"}
    assert all(set(b) == shape and b["source"] == "measured" for b in data["baselines"])
    assert data["baseline_runs"][0]["training"]["I"]["demonstrations"] == 9


def test_the_tiny_model_reproduces_its_training_structures_roughly(tiny_model, tiny_data):
    """SD+G on its own training scenes: each block within about an edge of a gold cell (matched)."""
    from scipy.optimize import linear_sum_assignment

    from spg.baselines.predict import Query, predict_many

    assert tiny_model.objective == "diffusion-x0"
    demos, _ = load_demos([tiny_data / "I"])
    errors = []
    for d in demos:
        ex = demo_example(d)
        table_z = (d.edge / 2 - d.start_head[2]) / d.edge
        moved = frozenset(i for i, m in zip(ex.ids, ex.moved) if m)
        p = predict_many(tiny_model, [Query(ex, table_z, moved, 1, 0)])[0]
        cost = np.abs(p.targets[ex.moved][:, None] - ex.targets[ex.moved][None]).max(axis=2)
        rows, cols = linear_sum_assignment(cost)
        errors.append(cost[rows, cols].mean())
    assert np.mean(errors) < 1.2  # edges; noise prediction at this size is off by ~20 edges


def test_scene_augmentation_moves_and_drops_only_what_the_targets_do_not_depend_on(tiny_data):
    from spg.baselines.augment import relay_scene
    from spg.baselines.batching import collate
    from spg.baselines.features import build_vocab

    demos, _ = load_demos([tiny_data / "I"])
    examples = [demo_example(d) for d in demos]
    b = collate(examples, build_vocab(e.instruction for e in examples))
    a = relay_scene(b, 4.0, 0.5, torch.Generator().manual_seed(0), permute=False)
    shift = (a.positions - b.positions) * 10.0  # POSITION_SCALE: back to edges
    assert torch.all(shift[..., 2] == 0) and shift[..., :2].abs().max() <= 4.0 + 1e-5
    assert shift[..., :2].abs().max() > 1.0  # something moved
    assert torch.equal(a.mask & b.moved, b.mask & b.moved)  # no structure block is dropped
    dropped = b.mask & ~a.mask
    assert dropped.any() and not (dropped & b.moved).any()
    assert torch.equal(a.targets, b.targets) and torch.equal(a.rank, b.rank)  # untouched by relay_scene
    # permuted: each scene's initial positions are the same set, in another order
    p = relay_scene(b, 0.0, 0.0, torch.Generator().manual_seed(0))
    for i, e in enumerate(examples):
        n = len(e.ids)
        before = sorted(map(tuple, b.positions[i, :n].tolist()))
        assert sorted(map(tuple, p.positions[i, :n].tolist())) == before
    assert not torch.equal(p.positions, b.positions)
