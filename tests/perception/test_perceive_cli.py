"""`spg perceive` and `spg demos generate --observations` through the real entry point."""

from __future__ import annotations

import json

from spg.perception.grounding_train import save_grounder


def test_generate_images_only_then_perceive(spg, tiny_grounder, tmp_path):
    model, report = tiny_grounder
    neural = tmp_path / "neural"
    save_grounder(model, neural, report)
    out = tmp_path / "demos"
    spg(
        "demos",
        "generate",
        "--concept",
        "tower",
        "--sizes",
        "2",
        "--count",
        "1",
        "--out",
        out,
        "--observations",
        "images",
        "--color",
        "chocolate",
        check=True,
    )
    demo = out / "tower_2_0"
    assert json.loads((demo / "demo.json").read_text())["observations"] == "images"
    png = tmp_path / "seen.png"
    res = spg("perceive", demo, "--png", png, "--neural-dir", neural, "--json", check=True)
    data = json.loads(res.stdout)
    assert data["keyframe"].endswith("keyframe_02_rgb.png")
    assert len(data["objects"]) >= 4
    assert all(len(o["box"]) == 5 and set(o["colors"]) == {"red", "blue", "green"} for o in data["objects"])
    assert png.stat().st_size > 1000


def test_perceive_and_generate_errors(spg, tmp_path):
    res = spg("perceive", tmp_path / "nothing.png", check=False)
    assert res.returncode != 0 and "error:" in res.stderr and "nothing.png" in res.stderr
    assert "Traceback" not in res.stderr
    res = spg(
        "demos", "generate", "--concept", "tower", "--out", tmp_path, "--observations", "pixels", check=False
    )
    assert res.returncode != 0 and "--observations: expected one of scene, images" in res.stderr
