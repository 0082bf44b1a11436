"""`spg baseline train` and `spg eval --baseline`, as a user runs them."""

import json

from spg.eval.reference import paper_library
from spg.library import save_library
from tests.cli.conftest import run_in_process as _spg


def test_train_then_eval_with_measured_baseline_rows(tiny_data, tmp_path):
    model = tmp_path / "model.pt"
    r = _spg(
        "baseline",
        "train",
        "--kind",
        "neural",
        "--data",
        tiny_data / "I",
        "--out",
        model,
        "--small",
        "--steps",
        "30",
        "--seed",
        "1",
        "--discriminator-steps",
        "40",
    )
    assert r.returncode == 0, r.stderr
    assert "on 9 demonstrations" in r.stdout and model.is_file()
    assert "discriminator: " in r.stdout and "real states" in r.stdout
    lib = tmp_path / "lib.json"
    save_library(paper_library("I"), lib)
    r = _spg(
        "eval",
        "--library",
        lib,
        "--datasets",
        "I",
        "--no-physics",
        "--per-size",
        "1",
        "--baseline",
        model,
        "--json",
    )
    assert r.returncode == 0, r.stderr
    data = json.loads(r.stdout)
    rows = data["report"]["baselines"]
    assert [(b["model"], b["dataset"], b["kind"]) for b in rows] == [
        ("SD", "I", "simple"),
        ("SD", "I", "complex"),
        ("SD+G", "I", "simple"),
        ("SD+G", "I", "complex"),
    ]
    assert set(data["report"]["summaries"][0]) < set(rows[0])
    assert rows[0]["iou"]["n"] == 9 * 3 and rows[0]["source"] == "measured"
    assert data["report"]["baseline_runs"][0]["training"]["I"]["demonstrations"] == 9
    t1 = next(t for t in data["tables"] if t["key"] == "table1")
    assert [row["model"] for row in t1["rows"]][:3] == [
        "SPG (ours, measured)",
        "SD (measured)",
        "SD+G (measured)",
    ]
    assert any("trained on 9 learning demonstrations" in n for n in data["report"]["notes"])
    assert any("SD+G discriminator learned from" in n for n in data["report"]["notes"])
    assert any(
        "SD+G: perfect grounder" in n and "learned discriminator" in n for n in data["report"]["notes"]
    )


def test_bad_inputs_are_one_line_errors(tmp_path):
    r = _spg("baseline", "train", "--kind", "transformer", "--data", tmp_path, "--out", tmp_path / "m.pt")
    assert r.returncode == 2 and "unknown baseline kind 'transformer'" in r.stderr
    r = _spg("baseline", "train", "--data", tmp_path, "--out", tmp_path / "m.pt")
    assert r.returncode == 2 and "no demo.json below this folder" in r.stderr
    assert not (tmp_path / "m.pt").exists()
    (tmp_path / "junk.pt").write_text("junk")
    save_library(paper_library("I"), tmp_path / "lib.json")
    r = _spg(
        "eval",
        "--library",
        tmp_path / "lib.json",
        "--datasets",
        "I",
        "--no-physics",
        "--baseline",
        tmp_path / "junk.pt",
    )
    assert r.returncode == 2 and "junk.pt: corrupt or unreadable baseline model" in r.stderr
    assert "Traceback" not in r.stderr


def test_train_demos_adds_generated_demonstrations_and_prints_the_fit(tiny_data, tmp_path):
    model = tmp_path / "m.pt"
    r = _spg(
        "baseline", "train", "--data", tiny_data / "I", "--out", model, "--small", "--steps", "20",
        "--discriminator-steps", "0", "--train-demos", "6",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    assert "on 15 demonstrations" in r.stdout and "edges/block" in r.stdout and model.is_file()
    r = _spg("baseline", "train", "--data", tiny_data / "I", "--out", model, "--train-demos", "-1")
    assert r.returncode == 2 and "--train-demos must be 0 or more" in r.stderr
