"""A small pre-training run shared by the neural tests (a few hundred demos, few epochs)."""

from __future__ import annotations

from pathlib import Path

import pytest

from spg.neural.corpus import CorpusConfig
from spg.neural.fitting import FitConfig
from spg.neural.train import PretrainConfig, PretrainReport, pretrain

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


@pytest.fixture(scope="session")
def small_run(tmp_path_factory: pytest.TempPathFactory) -> tuple[Path, PretrainReport]:
    """Checkpoint directory and report of the small pre-training run."""
    out = tmp_path_factory.mktemp("neural") / "ckpt"
    return out, pretrain(out, SMALL, progress=False)
