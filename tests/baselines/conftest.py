"""A tiny neural baseline trained once per session on exact lattice demonstrations of 3 concepts."""

import pytest

from spg.baselines.train import TrainConfig, load_demos, train_baseline
from tests.library.conftest import write_lattice_dataset

CONCEPTS = ("row", "tower", "staircase")
TINY = TrainConfig(
    steps=150,
    batch=8,
    d_model=16,
    layers=1,
    diffusion_steps=8,
    discriminator_steps=300,
    eval_every=50,
    paraphrases=2,
    lr_drops=0,
    patience=10,
)


@pytest.fixture(scope="session")
def tiny_data(tmp_path_factory):
    return write_lattice_dataset(tmp_path_factory.mktemp("bl_data"), "I", concepts=CONCEPTS)


@pytest.fixture(scope="session")
def tiny_model(tiny_data):
    demos, files = load_demos([tiny_data / "I"])
    return train_baseline(demos, TINY, sources=[str(f) for f in files])
