"""docs/extending.md, "A baseline": a baseline kind registered in BASELINE_KINDS (here the
transformer with one layer more) is trained, saved, loaded and run by the baseline kinds
registry's own test, unchanged, and `spg baseline train --kind` accepts it."""

from __future__ import annotations

import dataclasses

from spg.baselines.registry import BASELINE_KINDS, BaselineKind
from tests.baselines import test_registry_kinds as kinds_test


def _train_deeper(demos, config, kind, log, sources):
    """The neural baseline with one more transformer layer."""
    neural = BASELINE_KINDS.get("neural")
    return neural.train(demos, dataclasses.replace(config, layers=config.layers + 1), kind, log, sources)


def test_a_registered_baseline_kind_runs_the_registry_test(monkeypatch, tiny_data, tmp_path):
    deeper = BaselineKind(
        "the neural baseline, one layer deeper", _train_deeper, BASELINE_KINDS.get("neural").load
    )
    monkeypatch.setitem(BASELINE_KINDS._items, "neural-deeper", deeper)
    kinds_test.test_every_kind_trains_saves_loads_and_predicts("neural-deeper", tiny_data, tmp_path)
