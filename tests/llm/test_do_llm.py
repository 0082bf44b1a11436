"""`spg do --llm-url`: the instruction read by a model, end to end against the local STUB server.

The stub is not a language model: it returns the answer a test queues. The answer is JSON data,
typed by our validators; a malformed answer or one naming a constraint kind that does not exist
is exit 2 with the field named, nothing moves and no RESULT.json is written.
"""

import json

import pytest

from spg.agent.constraint_json import ConstraintDataError, constraints_from_json
from spg.agent.constraints import constraint_json
from spg.agent.reading import read_instruction
from spg.concepts import paper_concepts_source
from spg.library import Library, save_library
from spg.library.store import add_program
from spg.llm.reading import LLMReadingError, parse_reading
from tests.contract import DO_KEYS, EXECUTE_KEYS

# What the stub answers: a tower of 4 red-and-blue blocks, colours alternating. The instruction's
# words say something else on purpose (a row of yellow blocks), so only the model's reading can
# explain what gets built.
ANSWER = json.dumps(
    {
        "structure": {"concept": "tower", "sizes": [4], "color": None, "shape": None},
        "constraints": [
            {
                "kind": "alternating",
                "args": {
                    "attribute": "color",
                    "values": [{"color": "red", "shape": None}, {"color": "blue", "shape": None}],
                },
            }
        ],
    }
)
INSTRUCTION = "put up four blocks, one on the other, red and blue taking turns"


@pytest.fixture
def library(tmp_path):
    lib = add_program(Library(), paper_concepts_source(), "paper_concepts.spg")
    path = tmp_path / "lib.json"
    save_library(lib, path)
    return path


def test_do_builds_what_the_model_read(stub_llm, spg_inproc, library, tmp_path, monkeypatch):
    monkeypatch.setenv("SPG_LLM_API_KEY", "test-key-not-secret")
    out = tmp_path / "r.json"
    stub_llm.answers.append(f"```json\n{ANSWER}\n```")
    code, _, err = spg_inproc(
        "do", INSTRUCTION, "--library", library, "--seed", "2", "--out", out,
        "--llm-url", stub_llm.url, "--llm-model", "stub-model",
    )  # fmt: skip
    assert code == 0, err
    data = json.loads(out.read_text())
    assert EXECUTE_KEYS | DO_KEYS <= set(data)
    assert data["understood"].endswith("(read by the llm reader, model stub-model)")
    assert data["call"] == "tower(4, filter('any', 'any'))"
    assert [c["kind"] for c in data["constraints"]] == ["alternating"]
    assert data["checks"] and all(c["satisfied"] for c in data["checks"])
    # built: 4 blocks stacked, colours red/blue alternating from the bottom up
    final = {o["id"]: o for o in data["final_scene"]}
    placed = sorted((final[a["object_id"]] for a in data["assignment"]), key=lambda o: o["position"][2])
    assert len(placed) == 4 and len({round(o["position"][0], 3) for o in placed}) == 1
    colours = [o["color"] for o in placed]
    assert set(colours) == {"red", "blue"} and all(a != b for a, b in zip(colours, colours[1:]))
    body = stub_llm.requests[0]["body"]
    assert body["model"] == "stub-model" and INSTRUCTION in body["messages"][-1]["content"]
    assert stub_llm.requests[0]["headers"]["Authorization"] == "Bearer test-key-not-secret"


@pytest.mark.parametrize(
    ("answer", "message"),
    [
        ("Sure! Build a tower.", "the answer is not JSON"),
        (
            '{"structure": {"concept": "tower", "sizes": [4]}, '
            '"constraints": [{"kind": "levitating", "args": {}}]}',
            "field constraints.0.kind: unknown constraint kind 'levitating'",
        ),
        (
            '{"structure": {"concept": "tower", "sizes": [4]}, "constraints": '
            '[{"kind": "count", "args": {"op": "exactly", "n": 2, "subject": {"color": "red"}, "code": "import os"}}]}',
            "field constraints.0.args.code: Extra inputs are not permitted",
        ),
        ('{"structure": {"concept": "tower", "sizes": ["4"]}}', "field structure.sizes.0"),
    ],
)
def test_a_refused_answer_is_exit_2_and_nothing_is_written(
    stub_llm, spg_inproc, library, tmp_path, answer, message
):
    out = tmp_path / "r.json"
    stub_llm.answers.append(answer)
    code, _, err = spg_inproc(
        "do", "build a tower of size 4", "--library", library, "--out", out,
        "--llm-url", stub_llm.url, "--llm-model", "stub-model",
    )  # fmt: skip
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert code == 2 and len(lines) == 1, err
    assert lines[0].startswith("error:") and "the LLM's reading of" in lines[0] and message in lines[0]
    assert not out.exists()


def test_without_llm_url_the_grammar_reads_it(spg_inproc, library, tmp_path):
    out = tmp_path / "r.json"
    code, _, err = spg_inproc(
        "do", "build a tower of size 2 using red cubes", "--library", library, "--out", out
    )
    assert code == 0, err
    data = json.loads(out.read_text())
    assert data["understood"] == "Build a tower of size 2 using red cubes."  # no "(read by ...)" ending


@pytest.mark.parametrize(
    "text",
    [
        "Construct a staircase of size 5 such that all blocks have the same color as the block to their left. "
        "No block should have the same color as the block on top of it.",
        "build a row of size 6 such that every block on top of a red block is blue and no green cube is next to a "
        "blue or yellow block",
        "make a tower of total 5 blocks where at least 2 blocks are blue and the rest red",
        "build a tower of green dice as tall as the existing tower of white dice using only dice and no lego",
        "build a row of size 4 with alternating colors such that no two neighbouring blocks have the same shape",
    ],
)
def test_constraint_data_round_trips_through_the_typed_objects(text):
    reading = read_instruction(text)
    data = [constraint_json(c) for c in reading.constraints]
    assert constraints_from_json([{"kind": d["kind"], "args": d["args"]} for d in data]) == list(
        reading.constraints
    )


def test_constraint_data_errors_name_the_field():
    with pytest.raises(ConstraintDataError, match=r"field constraints\.1\.args\.direction: Input should be"):
        constraints_from_json(
            [
                {"kind": "total", "args": {"n": 3}},
                {"kind": "neighbour", "args": {"attribute": "color", "direction": "sideways"}},
            ]
        )
    with pytest.raises(LLMReadingError, match='unknown colour word "mauve"'):
        parse_reading('{"structure": {"concept": "tower", "sizes": [3], "color": "mauve"}}', "x")
