"""Every registered baseline kind trains a tiny model, saves it, loads it back through its loader
and predicts a structure for one of its training scenes.

A kind registered in spg.baselines.registry.BASELINE_KINDS (`spg baseline train --kind`) is run
here without a test of its own.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from spg.baselines.checkpoint import save_baseline
from spg.baselines.features import demo_example
from spg.baselines.predict import predict
from spg.baselines.registry import BASELINE_KINDS
from spg.baselines.train import load_demos
from tests.baselines.conftest import TINY


@pytest.mark.parametrize("name", BASELINE_KINDS.names())
def test_every_kind_trains_saves_loads_and_predicts(name, tiny_data, tmp_path):
    demos, files = load_demos([tiny_data / "I"])
    kind = BASELINE_KINDS.get(name)
    config = dataclasses.replace(TINY, steps=20, discriminator_steps=20)  # trained, not trained well
    model = kind.train(demos, config, name, lambda m: None, [str(f) for f in files])
    assert model.kind == name
    loaded = kind.load(save_baseline(model, tmp_path / f"{name}.pt"))
    demo = demos[0]
    ex = demo_example(demo)
    table_z = (demo.edge / 2 - demo.start_head[2]) / demo.edge
    p = predict(loaded, ex, table_z, samples=2, discriminator="analytic")
    assert p.moved_ids and p.targets.shape == ex.positions.shape and np.isfinite(p.targets).all()
