"""LLM Sketch and the scene-graph baseline prompt, against the STUB server (constraint reading: test_do_llm)."""

import pytest

from spg.demos.schema import load_demonstration
from spg.generalize.proposer import DemoPlans
from spg.library.learner import find_demo_files
from spg.llm.client import ChatClient, LLMConfig
from spg.llm.proposer import SceneGraphProposer
from spg.llm.scene_graph import demo_relations, relation_name
from spg.llm.sketch import llm_sketch
from spg.sketch.types import SketchError


def _client(stub):
    return ChatClient(LLMConfig(stub.url, "stub"))


def test_llm_sketch_reads_the_call(stub_llm):
    stub_llm.answers.append("```python\nStaircase(steps=4, objects=filter('cyan', 'lego'))\n```")
    s = llm_sketch(_client(stub_llm), "Construct a staircase of 4 steps using cyan legos")
    assert (s.concept, s.sizes, s.color, s.shape) == ("staircase", (4,), "cyan", "lego")
    assert (
        "current task: Construct a staircase of 4 steps"
        in stub_llm.requests[0]["body"]["messages"][-1]["content"]
    )


@pytest.mark.parametrize(
    "answer", ["__import__('os').system('echo hi')", "tower(3, objects=os.environ)", "I cannot help"]
)
def test_llm_sketch_refuses_what_our_parser_refuses(stub_llm, answer):
    stub_llm.answers.append(answer)
    with pytest.raises(SketchError, match="LLM's sketch"):
        llm_sketch(_client(stub_llm), "build a tower of 3 red cubes")


def test_relations_of_a_tower_demo_and_the_baseline_prompt(stub_llm, tower_demos):
    assert relation_name((1, 0, 1)) == "top_right" and relation_name((-1, 0, 0)) == "left"
    demos = [load_demonstration(f) for f in find_demo_files([tower_demos])]
    three = next(d for d in demos if len(d.keyframes) == 4)
    rel = demo_relations(three)
    assert rel[0] == [] and rel[1] == [] and rel[2] == ["top(1, 0)"]
    assert rel[3] == ["top(1, 0)", "top(2, 1)"]
    stub_llm.answers.append("def tower(n, objects):\n    keep_at_head(obj=objects)\n")
    prop = SceneGraphProposer(_client(stub_llm))
    cands = list(prop.propose("tower", ("n",), [DemoPlans(three, None, ())], {}))  # type: ignore[arg-type]
    assert len(cands) == 1 and cands[0].source.startswith("def tower")
    prompt = stub_llm.requests[0]["body"]["messages"][-1]["content"]
    assert "Scene 2 = [top(1, 0)]" in prompt and "def tower(n, objects):" in prompt
    assert "Example task:- Place all the objects to the right of each other." in prompt


def test_cli_sketch_offline_and_with_the_stub(stub_llm, spg_cli):
    import json

    off = spg_cli("sketch", "build a tower of 3 red cubes", "--json")
    assert off.returncode == 0 and json.loads(off.stdout)["call"] == "tower(3, filter('red', 'cube'))"
    stub_llm.answers.append("rewot(size=5, objects=filter('blue', 'dice'))")
    on = spg_cli(
        "sketch", "make a rewot of 5 blue dice", "--llm-url", stub_llm.url, "--llm-model", "stub", "--json"
    )
    assert on.returncode == 0, on.stderr
    assert json.loads(on.stdout) == {
        "concept": "rewot",
        "sizes": [5],
        "color": "blue",
        "shape": "dice",
        "call": "rewot(5, filter('blue', 'dice'))",
        "backend": "llm",
    }
    stub_llm.answers.append("import os")
    bad = spg_cli("sketch", "make a rewot", "--llm-url", stub_llm.url, "--llm-model", "stub")
    assert bad.returncode == 1 and "is not a call" in bad.stderr and "Traceback" not in bad.stderr
