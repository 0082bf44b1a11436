"""The learned SD+G discriminator: trained on the demonstrations' keyframes against perturbed ones."""

import dataclasses

import numpy as np
import pytest
import torch

from spg.baselines.checkpoint import BaselineError, load_baseline, save_baseline
from spg.baselines.discriminator import PERTURBATIONS, demo_states, pad_states, perturb
from spg.baselines.features import demo_example
from spg.baselines.predict import DISCRIMINATORS, predict
from spg.concepts import paper_concepts
from spg.core.registry import UnknownNameError
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import TaskSpec


@pytest.fixture(scope="module")
def unseen_tower():
    """A tower of 6 (the training demonstrations show sizes 3, 4, 5), built on the lattice."""
    rng = np.random.default_rng(11)
    return lattice_demo(paper_concepts(), TaskSpec("tower", (6,), "blue", "lego"), rng, program="tower")


def test_it_tells_an_unseen_real_structure_from_perturbed_ones(tiny_model, unseen_tower):
    record = tiny_model.training["discriminator"]
    assert record["states"] > 9 and set(record["held_out_accuracy"]) == {"real", *PERTURBATIONS}
    states = pad_states(demo_states(unseen_tower))
    disc = tiny_model.discriminator
    gen = torch.Generator().manual_seed(3)
    with torch.no_grad():
        real = disc(states.positions, states.member, states.mask)
        assert (real > 0).float().mean() >= 0.8
        for i, name in enumerate(PERTURBATIONS):
            fake = perturb(states, gen, i)
            wrong = disc(fake.positions, fake.member, fake.mask)
            assert wrong.mean() < real.mean(), name


def test_the_learned_ranking_keeps_the_standing_sample(tiny_model, unseen_tower):
    ex = demo_example(unseen_tower)
    table_z = (unseen_tower.edge / 2 - unseen_tower.start_head[2]) / unseen_tower.edge
    good = ex.targets.copy()
    floating = good.copy()
    top = np.flatnonzero(ex.moved)[np.argmax(good[ex.moved][:, 2])]
    floating[top] += (0.0, 0.0, 1.5)  # the top block hangs in the air
    inside = good.copy()
    inside[top] = good[np.flatnonzero(ex.moved)[0]] + 0.1  # pushed into the bottom block
    draws = np.stack([floating, inside, good])
    scores = DISCRIMINATORS.get("learned")(tiny_model, ex.positions, ex.moved, draws, table_z)
    assert int(np.argmax(scores)) == 2 and scores[2] > 0.5
    analytic = DISCRIMINATORS.get("analytic")(tiny_model, ex.positions, ex.moved, draws, table_z)
    assert int(np.argmax(analytic)) == 2
    with pytest.raises(UnknownNameError, match="unknown SD\\+G discriminator 'oracle'"):
        predict(tiny_model, ex, table_z, frozenset(ex.ids), 2, 0, "oracle")


def test_checkpoint_keeps_it_and_an_old_model_without_one_says_so(tiny_model, tmp_path, unseen_tower):
    back = load_baseline(save_baseline(tiny_model, tmp_path / "m.pt"))
    for a, b in zip(back.discriminator.parameters(), tiny_model.discriminator.parameters()):
        assert torch.equal(a, b)  # bitwise: a saved and loaded copy, no arithmetic
    old = dataclasses.replace(tiny_model, discriminator=None)
    path = save_baseline(old, tmp_path / "old.pt")
    payload = torch.load(path, weights_only=True)
    payload["version"] = 1
    del payload["discriminator"], payload["discriminator_config"]
    torch.save(payload, path)
    loaded = load_baseline(path)
    assert loaded.discriminator is None
    ex = demo_example(unseen_tower)
    moved = frozenset(i for i, m in zip(ex.ids, ex.moved) if m)
    with pytest.raises(BaselineError, match="old.pt: this baseline model has no learned discriminator"):
        predict(loaded, ex, 0.0, moved, 2, 0, "learned")
    p = predict(loaded, ex, 0.0, moved, 2, 0, "analytic")
    assert set(p.moved_ids) == moved and p.samples == 2
