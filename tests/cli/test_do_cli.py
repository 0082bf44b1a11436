"""`spg do` end to end: exit codes 0/2/3/4, RESULT.json keys, chained calls, learning with --demos."""

import json

from spg.concepts import paper_concepts_source
from spg.library import Library, save_library
from spg.library.store import add_program
from tests.contract import DO_KEYS, EXECUTE_KEYS

LAMBDA1 = (
    "Construct a staircase of size 5 such that all blocks have the same color as the block to their left. "
    "No block should have the same color as the block on top of it."
)


def _library(tmp_path, keep=None):
    lib = add_program(Library(), paper_concepts_source(), "paper_concepts.spg")
    if keep is not None:
        lib = lib.restricted(keep)
    path = tmp_path / "lib.json"
    save_library(lib, path)
    return path


def _error_line(proc):
    lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error:"), proc.stderr
    return lines[0]


def test_lambda1_then_a_chained_call(tmp_path, spg):
    lib, out, png = _library(tmp_path), tmp_path / "r1.json", tmp_path / "r1.png"
    spg("do", LAMBDA1, "--library", lib, "--seed", "1", "--out", out, "--png", png, check=True)
    data = json.loads(out.read_text())
    assert EXECUTE_KEYS | DO_KEYS <= set(data) and data["error"] == "" and data["all_supported"]
    assert data["call"] == "staircase(5, filter('any', 'any'))" and png.stat().st_size > 1000
    assert [c["kind"] for c in data["constraints"]] == ["neighbour", "neighbour"]
    assert len(data["checks"]) == 3 and all(c["satisfied"] for c in data["checks"])
    assert len(data["assignment"]) == len(data["placements"]) == len(data["moves"]) == 15
    # the picture of the result is checked here too: rows of one colour, neighbouring rows differ
    final = {o["id"]: o for o in data["final_scene"]}
    z0, e = data["start_head"][2], data["edge"]
    rows = {}
    for a in data["assignment"]:
        o = final[a["object_id"]]
        rows.setdefault(round((o["position"][2] - z0) / e), set()).add(o["color"])
    assert all(len(r) == 1 for r in rows.values()) and all(rows[z] != rows[z + 1] for z in range(4))

    # chained: act in the final scene of the first call; the staircase is left alone
    out2 = tmp_path / "r2.json"
    free = [o for o in data["final_scene"] if o["id"] not in {a["object_id"] for a in data["assignment"]}]
    colour = free[0]["color"]
    proc = spg(
        "do",
        f"build a row of size 1 using {colour} blocks",
        "--library",
        lib,
        "--scene",
        out,
        "--out",
        out2,
        "--json",
    )
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["call"] == f"row(1, filter('{colour}', 'any'))"
    data2 = json.loads(out2.read_text())
    before = {o["id"]: o["position"] for o in data["final_scene"]}
    after = {o["id"]: o["position"] for o in data2["final_scene"]}
    staircase = [a["object_id"] for a in data["assignment"]]
    assert all(max(abs(p - q) for p, q in zip(before[i], after[i])) < 2e-3 for i in staircase)
    assert data2["moves"][0]["object_id"] not in staircase


def test_bad_input_exits_2_cannot_be_done_exits_4_and_nothing_is_written(tmp_path, spg):
    lib, out = _library(tmp_path), tmp_path / "r.json"
    proc = spg("do", "build a tower of size 3 using teal blocks", "--library", lib, "--out", out)
    assert proc.returncode == 2 and 'unknown colour word "teal"' in _error_line(proc)
    scene = tmp_path / "scene.json"
    scene.write_text(
        json.dumps({"objects": [{"id": 0, "color": "red", "shape": "cube", "position": [0, 0]}]})
    )
    proc = spg("do", "build a tower of size 1", "--library", lib, "--scene", scene, "--out", out)
    line = _error_line(proc)
    assert proc.returncode == 2 and str(scene) in line and "objects.0.position" in line
    assert not out.exists()

    # cannot be done: exit 4, the conflicting constraints named, nothing written
    proc = spg(
        "do",
        "build a row of size 3 such that exactly 2 blocks are blue. every block is red",
        "--library",
        lib,
        "--out",
        out,
    )
    line = _error_line(proc)
    assert (
        proc.returncode == 4
        and '"exactly two blocks are blue"' in line
        and '"every block is a red block"' in line
    )
    scene = tmp_path / "scene.json"
    scene.write_text(
        json.dumps(
            {
                "objects": [
                    {"id": i, "color": "red", "shape": "cube", "position": [-0.5 + 0.2 * i, 0, 0.025]}
                    for i in range(3)
                ]
            }
        )
    )
    proc = spg("do", "build a tower of size 4", "--library", lib, "--scene", scene, "--out", out)
    assert proc.returncode == 4 and "needs 4 blocks, the scene has 3" in _error_line(proc)
    assert not out.exists()


def test_unknown_concept_exits_3_then_is_learned_from_demos(tmp_path, spg):
    lib, out = _library(tmp_path, keep=["tower"]), tmp_path / "r.json"
    text = "build a staircase of size 3 using alternating red and blue blocks"
    proc = spg("do", text, "--library", lib, "--out", out)
    line = _error_line(proc)
    assert proc.returncode == 3 and "unknown concept 'staircase'" in line and "--demos" in line
    demos = tmp_path / "demos"
    spg(
        "demos",
        "generate",
        "--concept",
        "staircase",
        "--sizes",
        "3,4",
        "--count",
        "1",
        "--seed",
        "0",
        "--no-images",
        "--out",
        demos,
        check=True,
    )
    proc = spg("do", text, "--library", lib, "--demos", demos, "--analytic", "--out", out)
    assert proc.returncode == 0, proc.stderr
    stored = json.loads(lib.read_text())
    assert [c["name"] for c in stored["concepts"]] == ["tower", "staircase"]
    data = json.loads(out.read_text())
    assert data["call"].startswith("staircase(3") and all(c["satisfied"] for c in data["checks"])


def test_everyday_instruction_positions_and_refusals_that_help(tmp_path, spg):
    lib, out = _library(tmp_path), tmp_path / "r.json"
    spg(
        "do",
        "Could you pile up four dice? The bottom one should be white, please, and every block a different colour.",
        "--library",
        lib,
        "--out",
        out,
        check=True,
    )
    data = json.loads(out.read_text())
    assert data["call"].startswith("tower(4, filter('any', 'dice'))")
    kinds = [c["kind"] for c in data["constraints"]]
    assert kinds == ["total", "position", "all_different"]
    assert all(c["satisfied"] for c in data["checks"]) and len(data["checks"]) == 4
    scene = data["final_scene"]
    objects = scene["objects"] if isinstance(scene, dict) else scene
    colour_of = {o["id"]: o["color"] for o in objects}
    colours = [colour_of[a["object_id"]] for a in sorted(data["assignment"], key=lambda a: a["slot"])]
    assert colours[0] == "white" and len(set(colours)) == 4
    # a misspelt concept: exit 2, one line naming the word, with the reading it would build
    bad = spg(
        "do", "build a towr of size 4 using green cubes", "--library", lib, "--out", tmp_path / "x.json"
    )
    assert bad.returncode == 2
    line = _error_line(bad)
    assert '"towr"' in line and 'did you mean "tower": a tower of size 4 using green cubes?' in line
    # a new concept name only when no known concept fits, and the words it was taken from are said
    new = spg("do", "build a nice zigzag of size 3", "--library", lib, "--out", tmp_path / "y.json")
    assert new.returncode == 3
    assert "unknown concept 'nice_zigzag'" in new.stderr and 'the words "nice zigzag"' in new.stderr
    assert not (tmp_path / "x.json").exists() and not (tmp_path / "y.json").exists()
