"""The stored demo models (spg.baselines.demo_checkpoints) and how the demo's baseline section uses them."""

import dataclasses
import json
import shutil

import pytest

from spg.baselines.checkpoint import BaselineError, save_baseline
from spg.baselines.demo_checkpoints import (
    MODELS_DIR,
    RECORD_NAME,
    checkpoint_name,
    demos_digest,
    load_stored,
    record_entry,
    write_record,
)
from spg.baselines.train import load_demos
from spg.pipeline.sections.baselines import demo_model
from tests.baselines.conftest import TINY


@pytest.fixture(scope="module")
def tiny_demos(tiny_data):
    return load_demos([tiny_data / "I"])[0]


@pytest.fixture()
def stored_dir(tmp_path, tiny_model, tiny_demos):
    """A models folder holding the tiny model as Dataset I's stored checkpoint, with its record."""
    path = save_baseline(tiny_model, tmp_path / checkpoint_name("I"))
    from spg.baselines.checkpoint import load_baseline

    write_record({"I": record_entry(load_baseline(path), tiny_demos, ["make it"])}, tmp_path)
    return tmp_path


def _run_with(tmp_path, demos_dir):
    """A run folder whose data/I is `demos_dir`."""
    run = tmp_path / "run"
    shutil.copytree(demos_dir, run / "data" / "I")
    return run


def test_the_digest_names_the_demonstrations_not_their_order(tiny_demos):
    d = demos_digest(tiny_demos)
    assert d == demos_digest(list(reversed(tiny_demos)))
    assert d != demos_digest(tiny_demos[:-1])
    changed = [dataclasses.replace(tiny_demos[0], instruction="build a row of 9 blocks"), *tiny_demos[1:]]
    assert d != demos_digest(changed)


def test_a_stored_model_loads_with_its_record_and_knows_its_data(stored_dir, tiny_demos, tiny_model):
    stored = load_stored("I", stored_dir)
    assert stored.record["commands"] == ["make it"]
    assert stored.record["demonstrations"] == tiny_model.training["demonstrations"]
    assert stored.trained_on(tiny_demos)
    assert not stored.trained_on(tiny_demos[:-1])


def test_missing_or_bad_stored_models_are_one_line_errors(stored_dir, tmp_path):
    with pytest.raises(BaselineError, match="models.II"):
        load_stored("II", stored_dir)
    with pytest.raises(BaselineError, match="no such record"):
        load_stored("I", tmp_path / "nowhere")
    (stored_dir / checkpoint_name("I")).unlink()
    with pytest.raises(BaselineError, match="no such baseline model"):
        load_stored("I", stored_dir)
    (stored_dir / RECORD_NAME).write_text(json.dumps({"models": []}))
    with pytest.raises(BaselineError, match="field models"):
        load_stored("I", stored_dir)


def test_the_demo_re_measures_the_stored_model_on_its_training_scenes(stored_dir, tiny_data, tmp_path):
    run = _run_with(tmp_path, tiny_data / "I")
    model, note = demo_model("I", run, lambda m: None, TINY, stored_dir)
    again = model.training["demo_fit"]
    assert again["its_training_scenes"] is True and "its own training scenes" in note
    # the same scenes, the same seeded sampling: the stored record's fit, measured again
    assert again["error_edges"] == pytest.approx(model.training["fit"]["training"]["error_edges"], abs=1e-3)


def test_the_demo_says_when_its_run_is_not_the_stored_models_data(stored_dir, tiny_data, tmp_path):
    fewer = tmp_path / "fewer"
    concepts = sorted(p for p in (tiny_data / "I").iterdir() if p.is_dir())
    shutil.copytree(concepts[0], fewer / concepts[0].name)
    model, note = demo_model("I", _run_with(tmp_path, fewer), lambda m: None, TINY, stored_dir)
    assert model.training["demo_fit"]["its_training_scenes"] is False
    assert "NOT its training scenes" in note


def test_without_a_stored_model_the_demo_trains_one_and_says_so(tiny_data, tmp_path):
    run = _run_with(tmp_path, tiny_data / "I")
    quick = dataclasses.replace(TINY, steps=20, discriminator_steps=0)
    model, note = demo_model("I", run, lambda m: None, quick, tmp_path / "empty")
    assert "trained in this run" in note and "demo_fit" not in model.training
    assert model.training["steps"] <= 40


def test_the_shipped_record_names_a_checkpoint_per_learning_dataset_and_its_fit():
    record = json.loads((MODELS_DIR / RECORD_NAME).read_text())
    for ds in ("I", "II"):
        entry = record["models"][ds]
        stored = load_stored(ds)
        assert stored.model.path is not None and stored.model.path.name == entry["file"] == checkpoint_name(
            ds
        )
        assert entry["seed"] == 0 and entry["commands"][-1].startswith("spg baseline train")
        assert (
            entry["fit"] == stored.model.training["fit"] and entry["steps"] == stored.model.training["steps"]
        )
