"""`spg execute` results replay; impossible requests and bad input fail clearly; `spg eval` prints tables."""

import json
import math
import re

from spg.concepts import paper_concepts_source


def _paper_program(tmp_path):
    prog = tmp_path / "paper.py"
    prog.write_text(paper_concepts_source())
    return prog


def test_result_actions_replay_to_the_placements(tmp_path, spg):
    out = tmp_path / "r.json"
    spg(
        "execute",
        "--program",
        _paper_program(tmp_path),
        "--call",
        "pyramid(3, filter('red', 'dice'))",
        "--seed",
        "2",
        "--out",
        out,
        check=True,
    )
    data = json.loads(out.read_text())
    edge, head, targets = data["edge"], list(data["start_head"]), []
    unit = {"right": (1, 0, 0), "left": (-1, 0, 0), "back": (0, 1, 0), "front": (0, -1, 0), "top": (0, 0, 1)}
    for action in data["actions"]:
        if m := re.match(r"move_head\('(\w+)'\)", action):
            head = [h + u * edge for h, u in zip(head, unit[m.group(1)])]
        elif m := re.match(r"restore_head\(([-\d.]+), ([-\d.]+), ([-\d.]+)\)", action):
            head = [float(v) for v in m.groups()]
        elif action.startswith("keep_at_head"):
            targets.append(head)
    assert len(targets) == len(data["placements"]) == 9
    for t, p in zip(targets, data["placements"]):
        assert math.dist(t, p["target"]) < 1e-3
    ids = {o["id"] for o in data["final_scene"]}
    assert {p["object_id"] for p in data["placements"]} <= ids and data["all_supported"]


# A block put two levels above the empty table: physics lets it fall (a tall tower would too, slowly).
LEDGE = """
def ledge(height, objects):
    for i in range(height):
        move_head(dir='top')
    keep_at_head(obj=objects)
"""


def test_impossible_and_bad_requests_fail_with_one_line(tmp_path, spg):
    prog = _paper_program(tmp_path)
    ledge = tmp_path / "ledge.spg"
    ledge.write_text(LEDGE)
    cases = [
        (ledge, "ledge(2, filter('red', 'cube'))", "does not stand"),
        (prog, "tower(-2, filter('red', 'cube'))", "sizes must be at least 1"),
        (prog, "tower(filter('red', 'cube'))", "missing argument"),
        (prog, "towr(3, filter('red', 'cube'))", "unknown concept 'towr'"),
    ]
    for program, call, fragment in cases:
        proc = spg("execute", "--program", program, "--call", call, "--out", tmp_path / "x.json", check=False)
        assert proc.returncode == 1, call
        lines = [ln for ln in proc.stderr.splitlines() if ln.strip()]
        assert len(lines) == 1 and fragment in lines[0] and lines[0].startswith("error:"), (call, proc.stderr)


def test_eval_prints_the_papers_tables(tmp_path, spg):
    lib = tmp_path / "lib.json"
    spg("library", "add", lib, "--program", _paper_program(tmp_path), check=True)
    proc = spg("eval", "--library", lib, "--datasets", "I", "--no-physics", "--per-size", "1", check=True)
    assert "Table 1: Program Accuracy" in proc.stdout and "0.83" in proc.stdout and "tasks in" in proc.stdout
