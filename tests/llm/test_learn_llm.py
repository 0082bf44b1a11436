"""Learning through the LLM proposer, end to end against the STUB server (no network, no model).

A correct answer is learned and verified by execution; a malicious one (`import os`) is refused
by our validator and never run; a wrong one is rejected by verification. The library is left
unchanged whenever learning fails.
"""

import json

import pytest

from spg.concepts import paper_concepts_source
from spg.core.registry import UnknownNameError
from spg.demos.episode import layout_for, run_lattice_episode
from spg.demos.schema import load_demonstration
from spg.generalize.proposer import ProposerOptions
from spg.lang import parse_call
from spg.library import Library, load_library, save_library
from spg.library.learner import LearnConfig, LearningError, find_demo_files, learn_concept
from spg.library.store import add_program
from spg.llm.registry import ProposerError, make_proposer
from spg.plan.api import PlanConfig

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


def _sketch_answers(sizes=(3, 4, 5)):
    """What the STUB answers for the Sketch of each tower demonstration (sorted: sizes 3, 4, 5)."""
    return [f"tower(height={n}, objects=filter('red', 'cube'))" for n in sizes]


def test_cli_learn_with_llm_sketch_and_proposer(stub_llm, tower_demos, tmp_path, spg_inproc):
    lib = tmp_path / "lib.json"
    save_library(add_program(Library(), paper_concepts_source(), "paper.spg").restricted(["row"]), lib)
    before = lib.read_bytes()
    args = ("learn", tower_demos, "--library", lib, "--proposer", "llm", "--llm-url", stub_llm.url,
            "--llm-model", "stub-model", "--analytic", "--expansions", "300")  # fmt: skip
    # 1. the Sketch answer is code, not a call of our language: refused, nothing else asked
    stub_llm.answers.append("__import__('os').system('echo hi')")
    code, _, err = spg_inproc(*args)
    assert (
        code != 0 and "tower_3/demo.json: field instruction: the LLM's sketch of" in err and "refused" in err
    )
    assert lib.read_bytes() == before and len(stub_llm.requests) == 1
    assert "current task: " in stub_llm.requests[0]["body"]["messages"][-1]["content"]
    # 2. good sketches, a malicious program: refused by our validator, never run
    stub_llm.answers += [*_sketch_answers(), "import os\nos.system('echo hi')"]
    code, _, err = spg_inproc(*args)
    assert code != 0 and "refused (never run)" in err and "error:" in err
    assert lib.read_bytes() == before
    # 3. a sketch with the wrong size for one demonstration: the program is rejected by verification
    stub_llm.answers += [*_sketch_answers((3, 3, 5)), TOWER]
    code, _, err = spg_inproc(*args)
    assert code != 0 and "no program reaches the threshold" in err and lib.read_bytes() == before
    # 4. all good: learned, and the provenance says the LLM sketched and proposed it
    stub_llm.answers += [*_sketch_answers(), TOWER]
    code, out, err = spg_inproc(*args, "--json")
    assert code == 0, err
    assert json.loads(out)["concept"] == "tower"
    entry = load_library(lib).get("tower")
    p = entry.provenance
    assert (p.proposer, p.sketcher, p.llm_model) == ("llm", "llm", "stub-model")
    assert load_library(lib).names == ("row", "tower")
    code, out, _ = spg_inproc("library", "show", lib, "tower")
    assert code == 0 and "sketch: llm; proposer: llm (model stub-model)" in out


def test_symbolic_learning_records_its_proposer_and_old_files_still_load(tower_demos, tmp_path, spg_inproc):
    lib = tmp_path / "lib.json"
    code, _, err = spg_inproc("learn", tower_demos, "--library", lib, "--analytic", "--expansions", "300")
    assert code == 0, err
    raw = json.loads(lib.read_text())
    prov = raw["concepts"][0]["provenance"]
    assert (prov["proposer"], prov["sketcher"], prov["llm_model"]) == ("symbolic", "grammar", "")
    code, out, _ = spg_inproc("library", "show", lib)
    assert (
        "sketch: grammar; proposer: symbolic" in out
        and "model" not in out.split("proposer:")[1].split("\n")[0]
    )
    # a library written before these fields existed: loads, shows no proposer line
    for key in ("proposer", "sketcher", "llm_model"):
        del prov[key]
    old = tmp_path / "old.json"
    old.write_text(json.dumps(raw))
    assert load_library(old).get("tower").provenance.proposer == ""
    code, out, _ = spg_inproc("library", "show", old)
    assert code == 0 and "tower(" in out and "proposer:" not in out


def test_curriculum_with_llm_sketch_reads_reversed_names_and_refuses_a_bad_answer(stub_llm, tmp_path):
    """Dataset II (reversed names) through the curriculum with the STUB's sketches, symbolic proposer."""
    from spg.cli.learn_cmd import _learn_config
    from spg.library.curriculum import CurriculumConfig, run_curriculum
    from spg.sketch.parser import parse_instruction
    from tests.library.conftest import write_lattice_dataset

    data = write_lattice_dataset(tmp_path / "data", "II", concepts=("row", "column"))
    files = sorted((data / "II" / "wor").rglob("demo.json")) + sorted(
        (data / "II" / "nmuloc").rglob("demo.json")
    )
    calls = [parse_instruction(load_demonstration(f).instruction).call_text() for f in files]
    assert calls[0].startswith("wor(") and calls[3].startswith("nmuloc(")
    stub_llm.answers += calls[:3] + ["nmuloc(objects=filter('red', 'cube'))"]  # the 4th gives no size
    learn = _learn_config("mcts+l+p", 300, 0.9, True, None, llm_url=stub_llm.url, llm_model="stub-model")
    lib = tmp_path / "lib.json"
    report = run_curriculum(data, "II", lib, CurriculumConfig(learn=learn, concepts=("row", "column")))
    ok, bad = report.records
    assert ok.ok and not bad.ok and "gives no integer size" in bad.message and "nmuloc_3_0" in bad.message
    saved = load_library(lib)
    assert saved.names == ("wor",)
    p = saved.get("wor").provenance
    assert (p.sketcher, p.proposer, p.llm_model) == ("llm", "symbolic", "stub-model")
    assert len(stub_llm.requests) == 4
