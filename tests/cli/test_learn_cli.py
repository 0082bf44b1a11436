"""`spg demos generate` -> `spg learn` -> `spg curriculum`, with physics-recorded demonstrations."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

from spg.concepts import paper_concepts
from spg.generalize import program_accuracy
from spg.lang import parse_program
from spg.library import load_library

L_SHAPE = """
def ell(size, objects):
    tower(size, objects)
    move_head('right')
    row(size - 1, objects)
"""


def test_learn_a_user_concept_under_a_new_name(tmp_path, spg):
    prog = tmp_path / "ell.py"
    prog.write_text(L_SHAPE)
    out = tmp_path / "demos"
    spg(
        "demos",
        "generate",
        "--concept",
        "ell",
        "--program",
        prog,
        "--rename",
        "hook",
        "--sizes",
        "3,4,5",
        "--count",
        "1",
        "--seed",
        "5",
        "--out",
        out,
        "--no-images",
        check=True,
    )
    lib = tmp_path / "lib.json"
    paper = tmp_path / "paper.py"
    paper.write_text("\n\n".join(paper_concepts()[n].source for n in ("row", "tower")))
    spg("library", "add", lib, "--program", paper, check=True)
    res = json.loads(spg("learn", out, "--library", lib, "--json", "--analytic", check=True).stdout)
    assert res["concept"] == "hook" and res["score"] >= 0.95
    learned = load_library(lib)
    gt = {**paper_concepts(), **{c.name: c for c in parse_program(L_SHAPE, known_concepts=paper_concepts())}}
    acc = program_accuracy(
        learned.get("hook").concept, learned.concepts(), gt["ell"], gt, sizes=range(1, 11), seeds=(0,)
    )
    assert acc.accuracy == 1.0, learned.get("hook").concept.source
    assert {"tower", "row"} <= learned.get("hook").concept.calls()


def test_box_jitter_of_ten_percent_still_gives_the_program(tmp_path, spg):
    lib = tmp_path / "lib.json"
    for concept in ("tower", "staircase"):
        out = tmp_path / concept
        spg(
            "demos",
            "generate",
            "--concept",
            concept,
            "--sizes",
            "3,4,5",
            "--count",
            "1",
            "--seed",
            "11",
            "--out",
            out,
            "--no-images",
            "--noise",
            "jitter=0.1",
            check=True,
        )
        spg("learn", out, "--library", lib, "--analytic", check=True)
    learned = load_library(lib)
    gt = paper_concepts()
    for concept in ("tower", "staircase"):
        acc = program_accuracy(learned.get(concept).concept, learned.concepts(), gt[concept], gt, seeds=(0,))
        assert acc.accuracy == 1.0, learned.get(concept).concept.source


def test_plan_flags_a_demonstration_that_does_not_match_its_instruction(tmp_path, spg):
    out = tmp_path / "row_as_tower"
    spg(
        "demos",
        "generate",
        "--concept",
        "row",
        "--rename",
        "tower",
        "--sizes",
        "4",
        "--count",
        "1",
        "--out",
        out,
        "--no-images",
        check=True,
    )
    lib = tmp_path / "lib.json"
    prog = tmp_path / "tower.py"
    prog.write_text(paper_concepts()["tower"].source)
    spg("library", "add", lib, "--program", prog, check=True)
    res = json.loads(
        spg("plan", out / "tower_4_0", "--library", lib, "--json", "--analytic", check=True).stdout
    )
    assert res["explained"] is False and "may not match its instruction" in res["verdict"]
    best = res["plans"][0]
    assert best["matched"] < best["expected"] and best["reward"] < 0.5 * best["expected"]


def test_sigint_leaves_a_valid_library_with_the_concepts_so_far(tmp_path, lattice_datasets_cli):
    lib = tmp_path / "lib.json"
    mine = [x for x in Path("/proc/self/status").read_text().splitlines() if x.startswith("SigIgn")]
    proc = subprocess.Popen(
        [
            sys.executable,
            "-c",
            "from spg.cli.main import run; run()",
            "curriculum",
            "--dataset",
            "I",
            "--data",
            str(lattice_datasets_cli),
            "--library",
            str(lib),
            "--analytic",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        # Ctrl-C as a terminal delivers it. In a full xdist run the worker that reaches this test has
        # SIGINT and SIGQUIT ignored at the kernel level (/proc/self/status SigIgn ...1007, only its
        # main thread alive; no test body sets it: a probe around every test saw no change). An
        # ignored signal stays ignored through exec, and Python then installs no SIGINT handler, so
        # the interrupt was lost and the child ran to its end, exit 0.
        preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL),
    )
    deadline = time.time() + 120
    n, last = 0, ""
    while time.time() < deadline and proc.poll() is None:
        try:  # the file as written (each save is atomic); the library is validated below
            n = len(json.loads(lib.read_text())["concepts"])
        except (OSError, ValueError, KeyError) as err:
            n, last = 0, f"{type(err).__name__}: {err}"
        if n >= 3:
            break
        time.sleep(0.05)
    try:  # the child's signal state (blocked, ignored, caught), named if the interrupt is lost
        masks = " ".join(
            line.replace("\t", "")
            for line in Path(f"/proc/{proc.pid}/status").read_text().splitlines()
            if line.startswith(("SigBlk", "SigIgn", "SigCgt"))
        )
    except OSError:
        masks = "not readable"
    proc.send_signal(signal.SIGINT)
    _out, err = proc.communicate(timeout=60)
    assert proc.returncode != 0, (
        f"the curriculum finished before it could be interrupted ({n} concepts seen; last read error: "
        f"{last or 'none'}; SIGCHLD handler here: {signal.getsignal(signal.SIGCHLD)}; the child's "
        f"signals before the interrupt: {masks}; this process's ignored signals at the start: {mine}): {err}"
    )
    names = load_library(lib).names
    assert 3 <= len(names) < 15
    assert (
        names
        == (
            "row",
            "column",
            "tower",
            "inverted_row",
            "inverted_column",
            "diagonal_45",
            "diagonal_135",
            "diagonal_225",
            "diagonal_315",
            "staircase",
        )[: len(names)]
    )


WALL = """
def wall(width, height, objects):
    for level in range(height):
        row(width, objects)
        move_head('top')
"""


def test_two_size_concept_is_learned_and_generalises(tmp_path, spg):
    prog = tmp_path / "wall.py"
    prog.write_text(WALL)
    out = tmp_path / "walls"
    spg(
        "demos",
        "generate",
        "--concept",
        "wall",
        "--program",
        prog,
        "--sizes",
        "3x2,4x3,2x4",
        "--count",
        "1",
        "--out",
        out,
        "--no-images",
        check=True,
    )
    lib = tmp_path / "lib.json"
    row = tmp_path / "row.py"
    row.write_text(paper_concepts()["row"].source)
    spg("library", "add", lib, "--program", row, check=True)
    spg("learn", out, "--library", lib, "--analytic", check=True)
    learned = load_library(lib)
    gt = {**paper_concepts(), **{c.name: c for c in parse_program(WALL, known_concepts=paper_concepts())}}
    acc = program_accuracy(
        learned.get("wall").concept, learned.concepts(), gt["wall"], gt, sizes=range(1, 7), seeds=(0,)
    )
    assert acc.accuracy == 1.0, learned.get("wall").concept.source
    result = tmp_path / "wall.json"
    spg(
        "execute",
        "--library",
        lib,
        "--call",
        "wall(5, 3, filter('blue', 'lego'))",
        "--out",
        result,
        check=True,
    )
    data = json.loads(result.read_text())
    assert len(data["placements"]) == 15 and data["all_supported"]


def test_unreadable_instruction_names_the_file_and_field(tmp_path, spg):
    out = tmp_path / "t"
    spg(
        "demos",
        "generate",
        "--concept",
        "tower",
        "--sizes",
        "3",
        "--count",
        "1",
        "--out",
        out,
        "--no-images",
        check=True,
    )
    demo = out / "tower_3_0" / "demo.json"
    data = json.loads(demo.read_text())
    data["instruction"] = "flurb glarp zzz"
    demo.write_text(json.dumps(data))
    proc = spg("learn", out, "--library", tmp_path / "lib.json", "--analytic", check=False)
    assert proc.returncode == 1
    assert str(demo) in proc.stderr and "field instruction" in proc.stderr and "Traceback" not in proc.stderr


def _mislabelled_staircases(root):
    import numpy as np

    from spg.demos.schema import save_demonstration
    from spg.demos.synthetic import lattice_demo
    from spg.ground.demonstration import TaskSpec

    gt = paper_concepts()
    rng = np.random.default_rng(4)
    files = []
    for n, program in ((3, None), (4, "pyramid"), (5, None)):
        demo = lattice_demo(gt, TaskSpec("staircase", (n,), "blue", "dice"), rng, program=program)
        path = root / f"staircase_{n}" / "demo.json"
        save_demonstration(demo, path)
        files.append(path)
    return files


def test_learn_refuses_a_mislabelled_demo_then_names_it_with_allow_outliers(tmp_path, spg):
    files = _mislabelled_staircases(tmp_path / "demos")
    lib = tmp_path / "lib.json"
    paper = tmp_path / "paper.py"
    paper.write_text(paper_concepts()["tower"].source)
    spg("library", "add", lib, "--program", paper, check=True)
    before = lib.read_text()
    refused = spg("learn", tmp_path / "demos", "--library", lib, "--analytic")
    assert refused.returncode != 0 and "Traceback" not in refused.stderr
    assert "error:" in refused.stderr and str(files[1]) in refused.stderr, refused.stderr
    assert "no program reproduces every demonstration block for block" in refused.stderr
    assert lib.read_text() == before
    ok = spg("learn", tmp_path / "demos", "--library", lib, "--analytic", "--allow-outliers", "1", "--json")
    assert ok.returncode == 0, ok.stderr
    res = json.loads(ok.stdout)
    assert res["outliers"] == [str(files[1])] and res["scores"][str(files[0])] == 1.0
    learned = load_library(lib)
    assert learned.get("staircase").provenance.outliers == (str(files[1]),)
    gt = paper_concepts()
    acc = program_accuracy(
        learned.get("staircase").concept, learned.concepts(), gt["staircase"], gt, seeds=(0,)
    )
    assert acc.accuracy == 1.0
    text = spg("learn", tmp_path / "demos", "--library", lib, "--analytic", "--allow-outliers", "1")
    assert f"outlier (allowed to disagree): {files[1]}" in text.stdout.replace("\n", ""), text.stdout
    assert "no demonstration showed" in text.stdout
    flat = text.stdout.replace("\n", "")
    assert f"{files[0]}: the program places all 6 blocks in the demonstration's cells" in flat, text.stdout
    assert f"{files[1]}: NOT reproduced (allowed to disagree)" in flat
    assert "explains all" not in flat.split("its plan")[0]  # the plan's verdict is labelled as the plan's
    shown = spg("library", "show", lib, "staircase", check=True).stdout.replace("\n", "")
    assert f"allowed to disagree: {files[1]}" in shown and "per demonstration: 1.000" in shown


def test_allow_outliers_must_not_be_negative(tmp_path, spg):
    proc = spg("learn", tmp_path, "--library", tmp_path / "lib.json", "--analytic", "--allow-outliers", "-1")
    assert proc.returncode == 2 and "--allow-outliers" in proc.stderr and "Traceback" not in proc.stderr
    (tmp_path / "I").mkdir()
    lib = tmp_path / "lib.json"
    proc = spg("curriculum", "--data", tmp_path, "--library", lib, "--analytic", "--allow-outliers", "-1")
    assert proc.returncode == 2 and "--allow-outliers" in proc.stderr and not lib.exists()
