"""The twin-tower corpus: structure, ground truth, determinism and the versioned file."""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.neural.boxes import boxes_of_blocks, positions_of_boxes
from spg.neural.corpus import (
    CORPUS_VERSION,
    KEEP_ACTION,
    CorpusConfig,
    CorpusError,
    build_corpus,
    load_corpus,
)
from spg.neural.datasets import lattice_policy_label, policy_samples, transitions
from spg.world.config import WorldConfig
from spg.world.geometry import Camera


@pytest.fixture(scope="module")
def corpus():
    return build_corpus(CorpusConfig(n_demos=60, seed=3))


def test_steps_follow_twin_towers(corpus):
    assert np.array_equal(np.diff(corpus.step_offsets), corpus.heights.sum(1))
    assert np.diff(corpus.frame_offsets).tolist() == (corpus.heights.sum(1) + 1).tolist()
    first = corpus.step_index == 0
    assert (corpus.step_action[first] == KEEP_ACTION).all() and (corpus.step_direction[first] == -1).all()
    assert (corpus.step_action[~first] == corpus.step_direction[~first]).all()
    text = corpus.instructions(0)
    assert text[0].startswith("put the ") and "start position" in text[0]
    assert all(
        ("on top of" in corpus.instructions(i)[1]) == (corpus.heights[i, 0] > 1)
        for i in range(corpus.n_demos)
    )
    h1 = int(corpus.heights[0, 0])
    assert any(r in text[h1] for r in ("right of", "left of", "behind", "in front of"))


def test_boxes_are_the_camera_projection(corpus):
    world = corpus.config.world
    cam = Camera(world.camera)
    for s in range(0, len(corpus.step_demo), 37):
        exact = cam.box_of_block(tuple(float(v) for v in corpus.target[s]), world.edge).as_tuple()
        assert np.allclose(corpus.head_after[s], exact, atol=1e-6)
    rng = np.random.default_rng(0)
    pts, yaw = rng.uniform(-0.5, 0.5, (20, 3)), rng.uniform(-1, 1, 20)
    ref = [
        cam.box_of_block(tuple(p), world.edge, (0, 0, math.sin(y / 2), math.cos(y / 2))).as_tuple()
        for p, y in zip(pts, yaw)
    ]
    assert np.allclose(boxes_of_blocks(cam, pts, world.edge, yaw), ref, atol=1e-12)
    assert np.allclose(
        positions_of_boxes(cam, boxes_of_blocks(cam, pts, world.edge), world.edge), pts, atol=1e-7
    )


def test_frames_and_labels(corpus):
    fr = corpus.frame_offsets[corpus.step_demo] + corpus.step_index + 1
    assert np.allclose(corpus.frame_positions[fr, corpus.step_object], corpus.target)
    on = corpus.frame_on_table
    z = corpus.frame_positions[..., 2]
    e = corpus.config.world.edge
    assert (on == (np.isfinite(z) & (np.abs(z - e / 2) < 0.25 * e))).all()
    init = corpus.frame_positions[corpus.frame_offsets[:-1]]
    d = np.linalg.norm(init[:, :, None, :2] - init[:, None, :, :2], axis=-1)
    d[:, np.arange(d.shape[1]), np.arange(d.shape[1])] = np.inf
    assert np.nanmin(d) >= 1.5 * e


def test_deterministic_and_file_round_trip(corpus, tmp_path):
    again = build_corpus(CorpusConfig(n_demos=60, seed=3))  # the same computation again: bitwise
    assert np.array_equal(again.frame_boxes, corpus.frame_boxes, equal_nan=True)
    assert not np.array_equal(build_corpus(CorpusConfig(n_demos=60, seed=4)).start, corpus.start)
    path = corpus.save(tmp_path / "c.npz")
    back = load_corpus(path)
    assert back.config == corpus.config and back.version == CORPUS_VERSION
    assert list(back.instruction) == list(corpus.instruction)
    assert [p.name for p in tmp_path.iterdir()] == ["c.npz"]


def test_corpus_errors_name_the_file(tmp_path):
    with pytest.raises(CorpusError, match="not found"):
        load_corpus(tmp_path / "x.npz")
    bad = tmp_path / "bad.npz"
    bad.write_bytes(b"junk")
    with pytest.raises(CorpusError, match=str(bad)):
        load_corpus(bad)
    old = tmp_path / "old.npz"
    np.savez(old, version=np.array("spg-twin-towers/0"))
    with pytest.raises(CorpusError, match="version"):
        load_corpus(old)


def test_training_sets(corpus):
    demos = np.arange(10)
    own, every = transitions(corpus, demos, False), transitions(corpus, demos, True)
    assert len(every.boxes) == len(own.boxes) + 5 * int(corpus.step_mask(demos).sum())
    pol = policy_samples(corpus, demos, True)
    assert set(np.unique(pol.action)) <= set(range(6)) and KEEP_ACTION in pol.action
    offsets = np.array([[0, 0, 0], [0, 0, 2], [1, 0, 1], [0, 0, -1], [-2, 0, 0]])
    assert lattice_policy_label(offsets).tolist() == [5, 4, 0, 0, 1]


def test_unknown_source():
    with pytest.raises(ValueError, match="unknown corpus source"):
        build_corpus(CorpusConfig(n_demos=2, source="nope", world=WorldConfig()))


def test_sim_source_matches_the_lattice():
    pytest.importorskip("pybullet")
    pytest.importorskip("spg.world.tabletop")
    sim = build_corpus(CorpusConfig(n_demos=3, seed=5, source="sim"))
    lattice = build_corpus(CorpusConfig(n_demos=3, seed=5))
    assert sim.config.source == "sim" and sim.step_supported.all()
    assert np.nanmax(np.abs(sim.frame_positions - lattice.frame_positions)) < 0.1 * sim.config.world.edge
    assert np.array_equal(sim.frame_on_table, lattice.frame_on_table)
