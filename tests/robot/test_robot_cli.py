"""`spg execute --robot panda`: RESULT.json carries the grasp, error and duration per placement; a video."""

from __future__ import annotations

import json

import imageio.v3 as iio

from spg.concepts import paper_concepts_source


def test_execute_with_the_panda_writes_grasps_and_a_video(tmp_path, spg) -> None:
    prog = tmp_path / "paper.py"
    prog.write_text(paper_concepts_source())
    out, gif = tmp_path / "r.json", tmp_path / "build.gif"
    call = "tower(2, filter('green', 'dice'))"
    spg(
        "execute",
        "--program",
        prog,
        "--call",
        call,
        "--robot",
        "panda",
        "--video",
        gif,
        "--seed",
        "5",
        "--out",
        out,
        check=True,
    )
    data = json.loads(out.read_text())
    assert data["error"] == "" and data["all_supported"] and len(data["placements"]) == 2
    for p in data["placements"]:
        assert {
            "object_id",
            "target",
            "final",
            "supported",
            "grasp",
            "placement_error_mm",
            "duration_s",
        } <= set(p)
        assert p["grasp"]["ok"] is True and p["placement_error_mm"] < 5.0 and p["duration_s"] > 1.0
    frames = iio.imread(gif, index=None)
    assert frames.ndim == 4 and frames.shape[0] > 10  # an animation of the arm at work, not one still


def test_unknown_robot_and_bad_video_name_are_bad_input(tmp_path, spg) -> None:
    prog = tmp_path / "paper.py"
    prog.write_text(paper_concepts_source())
    base = ["execute", "--program", prog, "--call", "tower(1)", "--out", tmp_path / "r.json"]
    proc = spg(*base, "--robot", "ur5", check=False)
    assert (
        proc.returncode == 2
        and "error: --robot: unknown robot 'ur5' (known: teleport, panda)" in proc.stderr + proc.stdout
    )
    proc = spg(*base, "--robot", "panda", "--video", tmp_path / "v.avi", check=False)
    assert (
        proc.returncode == 2
        and "--video" in proc.stderr + proc.stdout
        and ".gif or .mp4" in proc.stderr + proc.stdout
    )
    assert not (tmp_path / "r.json").exists()


def test_do_with_the_panda_records_grasps_and_satisfies_the_checks(tmp_path, spg) -> None:
    prog, lib, out = tmp_path / "paper.py", tmp_path / "lib.json", tmp_path / "do.json"
    prog.write_text(paper_concepts_source())
    spg("library", "add", lib, "--program", prog, check=True)
    text = "Construct a tower of total 3 blocks using alternating blue and red blocks."
    spg("do", text, "--library", lib, "--robot", "panda", "--seed", "1", "--out", out, check=True)
    data = json.loads(out.read_text())
    assert data["robot"] == "panda" and all(c["satisfied"] for c in data["checks"])
    assert [p["grasp"]["ok"] for p in data["placements"]] == [True] * 3
    assert all(p["placement_error_mm"] < 5.0 and p["duration_s"] > 1.0 for p in data["placements"])
