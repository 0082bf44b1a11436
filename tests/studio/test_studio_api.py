"""The studio's JSON API, through the standard library's HTTP client: save, learn, run (the agent of
`spg do`), and every error."""

from __future__ import annotations

import urllib.request
from pathlib import Path

import numpy as np

from spg.concepts import paper_concepts_source
from spg.demos.schema import load_demonstration
from spg.library import Library, load_library, save_library
from spg.library.learner import LearningError
from spg.library.store import add_program
from spg.studio.server import status_of
from tests.contract import DO_KEYS, EXECUTE_KEYS
from tests.studio.conftest import call

E = 0.05


def studio_library(tmp_path: Path) -> Path:
    """Where the studio_url fixture keeps its library."""
    return tmp_path / "ws" / "library.json"


def tower(n: int, color: str = "red", shape: str = "cube") -> dict:
    """The body of POST /api/demos for a tower of n placed by hand."""
    return {
        "instruction": f"build a tower of size {n} using {color} {shape}s",
        "placements": [{"cell": [0, 0, z], "color": color, "shape": shape} for z in range(n)],
    }


def test_page_and_vendored_three_js_are_served_without_a_cdn(studio_url: str) -> None:
    with urllib.request.urlopen(studio_url) as res:
        page = res.read().decode()
    assert (
        res.headers["Content-Type"] == "text/html" and '"three": "/static/three/three.module.min.js"' in page
    )
    assert "http://" not in page and "https://" not in page  # nothing fetched from elsewhere
    for name in (
        "studio.js",
        "three/three.module.min.js",
        "three/three.core.min.js",
        "three/OrbitControls.js",
    ):
        with urllib.request.urlopen(studio_url + "static/" + name) as res:
            text = res.read().decode()
            assert res.headers["Content-Type"] == "text/javascript" and len(text) > 1000
        if name == "studio.js":
            assert "http://" not in text and "https://" not in text
    status, world = call(studio_url + "api/world")
    assert (
        status == 200
        and world["edge"] == E
        and "red" in world["colors"]
        and world["shapes"] == ["cube", "dice", "lego"]
    )


def test_save_learn_run_round_trip(studio_url: str, tmp_path: Path) -> None:
    for n in (2, 3):
        status, out = call(studio_url + "api/demos", "POST", tower(n))
        assert status == 200, out
        assert out["concept"] == "tower" and out["demos"] == n - 1
        demo = load_demonstration(out["path"])  # the same files as `spg demos record`, images included
        assert len(demo.keyframes) == n + 1 and len(demo.images) == n + 1
        first = {o.id: o.pose.position for o in demo.keyframes[0].objects}
        moved = [
            o
            for o in demo.keyframes[-1].objects
            if np.linalg.norm(np.subtract(o.pose.position, first[o.id])) > E / 2
        ]
        got = sorted(
            tuple(int(v) for v in np.round(np.subtract(o.pose.position, demo.start_head) / E)) for o in moved
        )
        assert got == [(0, 0, z) for z in range(n)]
    status, listing = call(studio_url + "api/demos")
    assert status == 200 and len(listing["concepts"]["tower"]) == 2

    status, learned = call(studio_url + "api/learn", "POST", {"concept": "tower"})
    assert status == 200, learned
    assert "for " in learned["source"] and "keep_at_head" in learned["source"]
    assert load_library(learned["library"]).concepts()["tower"].source == learned["source"]
    status, lib = call(studio_url + "api/library")
    assert status == 200 and lib["concepts"]["tower"] == learned["source"]

    # run: the agent of `spg do` reads it, solves, builds in PyBullet; the answer is its RESULT.json
    status, result = call(
        studio_url + "api/run", "POST", {"instruction": "build a tower of size 6 using blue dice", "seed": 3}
    )
    assert status == 200, result
    assert EXECUTE_KEYS | DO_KEYS == set(result)
    assert (
        result["call"] == "tower(6, filter('blue', 'dice'))"
        and result["understood"] == "Build a tower of size 6 using blue dice."
        and result["all_supported"]
        and result["error"] == ""
    )
    assert [c["satisfied"] for c in result["checks"]] == [True]
    assert final_cells(result) == [(0, 0, z) for z in range(6)]
    assert set(final_kinds(result)) == {("blue", "dice")}


def final_cells(result: dict) -> list[tuple[int, ...]]:
    """The lattice cell (from the head's start) where each placed block rests in the final scene."""
    final = {o["id"]: o["position"] for o in result["final_scene"]}
    return [
        tuple(int(v) for v in np.round(np.subtract(final[p["object_id"]], result["start_head"]) / E))
        for p in result["placements"]
    ]


def final_kinds(result: dict) -> list[tuple[str, str]]:
    """(colour, shape) of each placed block, in build order."""
    kinds = {o["id"]: (o["color"], o["shape"]) for o in result["final_scene"]}
    return [kinds[p["object_id"]] for p in result["placements"]]


def test_run_follows_constraints_with_the_agent(studio_url: str, tmp_path: Path) -> None:
    save_library(
        add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), studio_library(tmp_path)
    )
    status, result = call(
        studio_url + "api/run",
        "POST",
        {"instruction": "build a row of size 5 using alternating red and blue blocks", "seed": 1},
    )
    assert status == 200, result
    assert result["call"] == "row(5, filter('any', 'any'))" and result["error"] == ""
    assert [c["kind"] for c in result["constraints"]] == ["alternating"]
    assert len(result["checks"]) == 2 and all(c["satisfied"] for c in result["checks"])
    # the final scene itself, not the checks: a row to the right, colours alternating
    assert final_cells(result) == [(x, 0, 0) for x in range(5)]
    colours = [c for c, _ in final_kinds(result)]
    assert set(colours) == {"red", "blue"} and all(a != b for a, b in zip(colours, colours[1:]))


def test_errors_name_the_field_and_use_the_cli_statuses(studio_url: str, tmp_path: Path) -> None:
    bad_cell = {
        "instruction": "build a tower of size 1",
        "placements": [{"cell": [0, 0], "color": "red", "shape": "cube"}],
    }
    status, out = call(studio_url + "api/demos", "POST", bad_cell)
    assert status == 400 and "placements.0.cell" in out["error"]
    status, out = call(studio_url + "api/demos", "POST", raw=b"{not json")
    assert status == 400 and "not valid JSON" in out["error"]
    status, out = call(studio_url + "api/demos", "POST", tower(2, "blue"))
    assert status == 200  # "blue cubes" instruction, blue cubes placed
    wrong = tower(2)
    wrong["placements"][1]["color"] = "green"
    status, out = call(studio_url + "api/demos", "POST", wrong)
    assert status == 400 and "step 2" in out["error"] and "green cube does not match" in out["error"]
    floating = tower(1)
    floating["placements"][0]["cell"] = [0, 0, 1]
    status, out = call(studio_url + "api/demos", "POST", floating)
    assert status == 400 and "step 1" in out["error"] and "would float" in out["error"]
    status, out = call(
        studio_url + "api/demos", "POST", {"instruction": "hello", "placements": tower(1)["placements"]}
    )
    assert status == 400 and "instruction" in out["error"]
    status, out = call(studio_url + "api/learn", "POST", {"concept": "castle"})
    assert status == 400 and "no saved demonstrations of 'castle'" in out["error"]
    status, out = call(studio_url + "api/learn", "POST", {"concept": "../.."})
    assert status == 400
    status, out = call(studio_url + "api/run", "POST", {"instruction": "build a castle of size 3"})
    assert status == 404 and "unknown concept 'castle'" in out["error"] and "--demos" in out["error"]
    save_library(
        add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), studio_library(tmp_path)
    )
    status, out = call(
        studio_url + "api/run", "POST", {"instruction": "build a tower of size 3 using teal blocks"}
    )
    assert status == 400 and 'unknown colour word "teal"' in out["error"]
    status, out = call(
        studio_url + "api/run",
        "POST",
        {"instruction": "build a tower of size 3 such that exactly 2 blocks are blue. every block is red"},
    )
    assert status == 422
    assert '"exactly two blocks are blue"' in out["error"] and '"every block is a red block"' in out["error"]
    status, out = call(
        studio_url + "api/run", "POST", {"instruction": "build a tower of size 3", "seed": "x"}
    )
    assert status == 400 and "seed" in out["error"]
    assert call(studio_url + "static/../api.py")[0] == 404
    assert call(studio_url + "api/nothing", "POST", {})[0] == 404
    assert status_of(LearningError("could not learn")) == 422
