"""Broken checkpoints are one clear CheckpointError naming the file, never a raw traceback."""

from __future__ import annotations

import shutil

import pytest
import torch

from spg.neural.checkpoints import CHECKPOINT_VERSION, FILES, CheckpointError, load_modules


@pytest.fixture()
def ckpt(small_run, tmp_path):
    out, _ = small_run
    copy = tmp_path / "ckpt"
    shutil.copytree(out, copy)
    return copy


def test_missing_directory(tmp_path):
    with pytest.raises(CheckpointError, match="not found") as err:
        load_modules(tmp_path / "nowhere")
    assert str(tmp_path / "nowhere") in str(err.value)


def test_missing_file(ckpt):
    (ckpt / FILES["vae"]).unlink()
    with pytest.raises(CheckpointError, match="missing") as err:
        load_modules(ckpt)
    assert str(ckpt / FILES["vae"]) in str(err.value)


def test_corrupt_file(ckpt):
    path = ckpt / FILES["reactive_policy"]
    path.write_bytes(path.read_bytes()[:200])
    with pytest.raises(CheckpointError, match="corrupt") as err:
        load_modules(ckpt)
    assert str(path) in str(err.value)


def test_garbage_file(ckpt):
    path = ckpt / FILES["table_classifier"]
    path.write_text("not a checkpoint")
    with pytest.raises(CheckpointError) as err:
        load_modules(ckpt)
    assert str(path) in str(err.value)


def test_wrong_version(ckpt):
    path = ckpt / FILES["action_simulator"]
    payload = torch.load(path, weights_only=True)
    payload["version"] = CHECKPOINT_VERSION + 1
    torch.save(payload, path)
    with pytest.raises(CheckpointError, match="version") as err:
        load_modules(ckpt)
    assert str(path) in str(err.value)


def test_wrong_module_and_weights(ckpt):
    sim, pol = ckpt / FILES["action_simulator"], ckpt / FILES["reactive_policy"]
    shutil.copy(pol, sim)
    with pytest.raises(CheckpointError, match="expected 'action_simulator'"):
        load_modules(ckpt)
    payload = torch.load(pol, weights_only=True)
    payload["module"] = "action_simulator"
    torch.save(payload, sim)
    with pytest.raises(CheckpointError, match="do not fit") as err:
        load_modules(ckpt)
    assert str(sim) in str(err.value)


def test_no_temp_files_left(small_run):
    out, _ = small_run
    assert sorted(p.name for p in out.iterdir()) == sorted(FILES.values())
