"""`spg do --demos DIR` with a folder written by `spg demos record`: a concept shown by cells only
(a castle: columns of two blocks, left to right) is learned from the paper's `tower` and built."""

import json

import numpy as np

from spg.concepts import paper_concepts_source
from spg.library import Library, load_library, save_library
from spg.library.store import add_program


def castle_cells(n):
    """What a person places for a castle of size n: n columns two blocks high, left to right."""
    return [[x, 0, z] for x in range(n) for z in range(2)]


def test_recorded_demonstrations_teach_spg_do_an_unknown_concept(tmp_path, spg):
    lib = tmp_path / "lib.json"
    save_library(
        add_program(Library(), paper_concepts_source(), "paper_concepts.spg").restricted(["tower"]), lib
    )
    demos = tmp_path / "castle"
    for n in (2, 3, 4):
        cells = tmp_path / f"castle_{n}.json"
        cells.write_text(json.dumps(castle_cells(n)))
        spg(
            "demos", "record", "--instruction", f"build a castle of size {n} using red cubes",
            "--cells", cells, "--seed", n, "--no-images", "--out", demos / f"c{n}", check=True,
        )  # fmt: skip
    assert "castle" not in load_library(lib).concepts()

    out = tmp_path / "r.json"
    text = "build a castle of size 5 such that no block has the same color as the block on top of it"
    proc = spg("do", text, "--library", lib, "--demos", demos, "--analytic", "--seed", "1", "--out", out)
    assert proc.returncode == 0, proc.stderr
    assert "learned castle from 3 demonstration(s)" in proc.stderr
    castle = load_library(lib).concepts()["castle"]  # stored, and built from the library's tower
    assert "for " in castle.source and "tower(" in castle.source

    data = json.loads(out.read_text())
    assert data["call"] == "castle(5, filter('any', 'any'))" and data["error"] == "" and data["all_supported"]
    assert len(data["checks"]) == 2 and all(c["satisfied"] for c in data["checks"])
    # the final scene itself: the blocks rest in the castle's cells, no block on one of its colour
    final = {o["id"]: o for o in data["final_scene"]}
    placed = [final[p["object_id"]] for p in data["placements"]]
    cells = [
        tuple(int(v) for v in np.round(np.subtract(o["position"], data["start_head"]) / data["edge"]))
        for o in placed
    ]
    assert sorted(cells) == sorted(tuple(c) for c in castle_cells(5))
    colour = {c: o["color"] for c, o in zip(cells, placed)}
    assert all(colour[(x, 0, 0)] != colour[(x, 0, 1)] for x in range(5))
