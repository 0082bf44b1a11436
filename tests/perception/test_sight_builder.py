"""`spg execute --perception`: a learned program run over the perceived blocks, acting by their perceived centres."""

from __future__ import annotations

import json
import math

from spg.concepts import paper_concepts_source
from spg.library import Library, save_library
from spg.library.store import add_program
from spg.perception.grounding_train import save_grounder


def paper_library(folder):  # type: ignore[no-untyped-def]
    lib = folder / "lib.json"
    save_library(add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), lib)
    return lib


def test_spg_execute_perception_builds_from_the_perceived_blocks(tmp_path, tiny_grounder, spg) -> None:
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)
    out = tmp_path / "RESULT.json"
    call = "tower(3, filter('red', 'dice'))"
    args = ("--library", paper_library(tmp_path), "--call", call, "--out", out, "--distractors", "0")
    spg("execute", *args, "--perception", "--neural-dir", tmp_path / "neural", check=True)
    data = json.loads(out.read_text())
    assert data["error"] == "" and data["all_supported"]
    where = {p["id"]: p["position"] for p in data["perceived"]}
    assert len(data["moves"]) == 3
    assert all(m["from"] == where[m["object_id"]] and isinstance(m["body"], int) for m in data["moves"])
    assert len({m["body"] for m in data["moves"]}) == 3
    # the tower stands on ground truth where the program put it, of red dice
    for p in data["placements"]:
        (o,) = [o for o in data["final_scene"] if math.dist(o["position"], p["target"]) < 0.01]
        assert (o["color"], o["shape"]) == ("red", "dice")


def test_spg_execute_perception_nudged_block_is_put_back(tmp_path, tiny_grounder, spg) -> None:
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)
    out = tmp_path / "RESULT.json"
    args = ("--library", paper_library(tmp_path), "--call", "tower(3, filter('red', 'dice'))", "--out", out)
    nd = ("--neural-dir", tmp_path / "neural", "--distractors", "0")
    spg("execute", *args, *nd, "--perception", "--nudge-after", "3", check=True)
    data = json.loads(out.read_text())
    assert [r["fixed"] for r in data["repairs"]] == [True]
    assert [m["repair"] for m in data["moves"]] == [False, False, False, True]
    assert spg("execute", *args, *nd, "--nudge-after", "3").returncode != 0  # a hook of --perception only
