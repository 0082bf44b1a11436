"""Learning through the LLM proposer, end to end against the STUB server (no network, no model).

A correct answer is learned and verified by execution; a malicious one (`import os`) is refused
by our validator and never run; a wrong one is rejected by verification. The library is left
unchanged whenever learning fails.
"""

import json

import pytest

from spg.core.registry import UnknownNameError
from spg.demos.schema import load_demonstration
from spg.generalize.proposer import ProposerOptions
from spg.lang import parse_call
from spg.library import Library, load_library
from spg.library.learner import LearnConfig, LearningError, find_demo_files, learn_concept
from spg.llm.registry import ProposerError, make_proposer
from spg.plan.api import PlanConfig
from spg.world.episode import layout_for, run_lattice_episode

TOWER = """```python
def tower(n, objects):
    for i in range(n):
        keep_at_head(obj=objects)
        move_head(dir='top')
```"""
ROW = "def tower(n, objects):\n    for i in range(n):\n        keep_at_head(obj=objects)\n        move_head(dir='right')\n"


def _learn(stub, tower_demos, answer, log):
    stub.answers.append(answer)
    proposer = make_proposer("llm", ProposerOptions(llm_url=stub.url, llm_model="stub", log=log.append))
    files = find_demo_files([tower_demos])
    demos = [load_demonstration(f) for f in files]
    return learn_concept(demos, Library(), LearnConfig(PlanConfig(expansions=300), proposer=proposer))


def test_correct_answer_is_learned_and_builds_towers_of_any_height(stub_llm, tower_demos):
    log = []
    outcome = _learn(stub_llm, tower_demos, TOWER, log)
    assert outcome.score >= 0.99 and log == []
    concepts = {"tower": outcome.entry.concept}
    import numpy as np

    layout = layout_for(
        concepts, parse_call("tower(7, filter('red', 'cube'))", concepts), np.random.default_rng(1)
    )
    run = run_lattice_episode(concepts, "tower(7, filter('red', 'cube'))", layout)
    zs = sorted(p.final[2] for p in run.trace.placements)
    assert len(zs) == 7 and zs[-1] - zs[0] == pytest.approx(6 * 0.05)
    prompt = stub_llm.requests[0]["body"]["messages"][-1]["content"]
    assert "# Function Call: tower(n = 3, objects = ObjSet_1)" in prompt
    assert "# Execution: keep_at_head(objects), move_head('top')" in prompt
    assert "some of the executions can be partially wrong" in prompt


def test_malicious_answer_is_refused_and_never_run(stub_llm, tower_demos, tmp_path):
    marker = tmp_path / "pwned"
    evil = (
        f"import os\ndef tower(n, objects):\n    os.system('touch {marker}')\n    keep_at_head(obj=objects)\n"
    )
    log = []
    with pytest.raises(LearningError, match="no valid candidate"):
        _learn(stub_llm, tower_demos, evil, log)
    assert not marker.exists()
    assert len(log) == 1 and "refused (never run)" in log[0] and "import" in log[0]


def test_wrong_answer_is_rejected_by_verification(stub_llm, tower_demos):
    log = []
    with pytest.raises(LearningError, match=r"no program reaches the threshold 0.9 on every demonstration"):
        _learn(stub_llm, tower_demos, ROW, log)
    assert log == []  # valid language: refused by verification, not by the validator


def test_llm_proposer_needs_url_and_model():
    with pytest.raises(ProposerError, match="--llm-url URL and --llm-model NAME"):
        make_proposer("llm")
    with pytest.raises(UnknownNameError, match="unknown proposer 'gpt'"):
        make_proposer("gpt")


def test_cli_learn_with_llm_proposer(stub_llm, tower_demos, tmp_path, spg_cli):
    lib = tmp_path / "lib.json"
    stub_llm.answers.append("import os\nos.system('echo hi')")
    bad = spg_cli(
        "learn",
        tower_demos,
        "--library",
        lib,
        "--proposer",
        "llm",
        "--llm-url",
        stub_llm.url,
        "--llm-model",
        "stub",
        "--analytic",
        "--expansions",
        "300",
    )
    assert bad.returncode != 0 and "refused (never run)" in bad.stderr and "error:" in bad.stderr
    assert not lib.exists()
    stub_llm.answers.append(TOWER)
    ok = spg_cli(
        "learn",
        tower_demos,
        "--library",
        lib,
        "--proposer",
        "llm",
        "--llm-url",
        stub_llm.url,
        "--llm-model",
        "stub",
        "--analytic",
        "--expansions",
        "300",
        "--json",
    )
    assert ok.returncode == 0, ok.stderr
    assert json.loads(ok.stdout)["concept"] == "tower"
    assert "tower" in load_library(lib).names
