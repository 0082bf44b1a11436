"""`spg eval --robot panda`: the arm builds the test tasks, and the scores are those of teleporting."""

from __future__ import annotations

import json

import pytest

from spg.concepts import paper_concepts
from spg.eval.results import EvalConfig
from spg.eval.scoring import run_task
from spg.eval.tasks import all_tasks
from spg.library import load_library
from spg.world.tabletop import TabletopEnv

# A "learned" tower that is really a row: scored against the paper's tower its IoU is well below 1,
# so the arm has to build both structures where teleporting puts them for the scores to agree.
WRONG_TOWER = """
def tower(height, objects):
    for i in range(height):
        keep_at_head(obj=objects)
        move_head(dir='right')
"""


def test_eval_with_the_panda_scores_what_teleporting_scores(tmp_path, spg) -> None:
    prog, lib = tmp_path / "learned.py", tmp_path / "lib.json"
    prog.write_text(WRONG_TOWER)
    spg("library", "add", lib, "--program", prog, check=True)
    flags = ["--datasets", "I", "--concepts", "tower", "--sizes", "2", "--per-size", "1", "--workers", "1"]
    proc = spg("eval", "--library", lib, *flags, "--robot", "panda", "--json", check=True)
    arm = json.loads(proc.stdout)["report"]
    assert arm["config"]["robot"] == "panda" and arm["physics_used"]
    # the same task (its scene laid out within the arm's reach) with the blocks teleported
    config = EvalConfig(concepts=("tower",), sizes=(2,), per_size=1, fast_path=False, robot="panda")
    (same_task,) = all_tasks(["I"], 1, 0, ("tower",), (2,))
    with TabletopEnv() as teleporting:
        ref = run_task(same_task, load_library(lib).concepts(), paper_concepts(), config, teleporting)
    (task,) = arm["tasks"]
    assert task["execution"] == ref.execution == "physics"
    assert task["gold_error"] == "" and task["note"] == ""
    assert ref.iou is not None and ref.iou < 0.8  # the wrong program is scored as wrong
    assert task["iou"] == pytest.approx(ref.iou, abs=0.02)  # placements differ by a millimetre at most
    assert task["call"] == ref.call and task["seed"] == ref.seed


def test_eval_names_an_unknown_concept(tmp_path, spg) -> None:
    proc = spg("eval", "--library", tmp_path / "none.json", "--concepts", "towr", check=False)
    assert proc.returncode != 0 and "error: --concepts: unknown concept 'towr'" in proc.stdout + proc.stderr
