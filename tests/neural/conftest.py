"""The small pre-training run's settings (a few hundred demos, few epochs); the run itself is the
session fixture `small_run` of tests/conftest.py, shared by the neural and goal tests."""

from __future__ import annotations

from spg.neural.corpus import CorpusConfig
from spg.neural.fitting import FitConfig
from spg.neural.train import PretrainConfig

SMALL = PretrainConfig(
    corpus=CorpusConfig(n_demos=300, seed=7),
    seed=7,
    held_out=0.2,
    threads=1,
    simulator=FitConfig(epochs=12, batch_size=256, lr=3e-3),
    policy=FitConfig(epochs=6, batch_size=256, lr=2e-3),
    classifier=FitConfig(epochs=6, batch_size=256, lr=1e-2),
    vae=FitConfig(epochs=2, batch_size=256, lr=1e-3),
)
