"""The LLM reading's decisions, model-free: what is refused (sizes 0 and -3, not JSON, extra
fields), what is accepted at the boundary (size 1), and the prompt's examples, which must be
answers parse_reading accepts and reads back to the grammar's reading."""

import json
import re

import pytest

from spg.agent.constraint_json import KIND_NAMES
from spg.agent.reader_registry import READERS, ReaderOptions
from spg.agent.reading import read_instruction
from spg.llm.reading import (
    EXAMPLES,
    PROMPT_HEAD,
    SYSTEM_PROMPT,
    LLMReadingError,
    parse_reading,
    reading_json,
    reading_messages,
)

TEXTS = (
    *EXAMPLES,
    "build a row of size 6 such that every block on top of a red block is blue",
    "build a pyramid of height 3 where no two neighbouring blocks have the same shape",
    "build a staircase of size 3 using lego",
)


def answer(sizes, **structure) -> str:
    return json.dumps({"structure": {"concept": "tower", "sizes": sizes, **structure}, "constraints": []})


@pytest.mark.parametrize("sizes", [[0], [-3], [4, 0], [2, -1]])
def test_a_size_below_one_is_refused_naming_the_field(sizes):
    with pytest.raises(LLMReadingError) as err:
        parse_reading(answer(sizes), "build a tower")
    assert str(err.value) == (
        'the LLM\'s reading of "build a tower" was refused: field structure.sizes: '
        f"sizes must be 1 or more, got {sizes}"
    )


@pytest.mark.parametrize("sizes", [[1], [3], [2, 1]])
def test_sizes_of_one_or_more_are_read(sizes):
    reading = parse_reading(answer(sizes), "build a tower", model="m")
    assert reading.sketch.sizes == tuple(sizes)
    assert (reading.reader, reading.reader_model) == ("llm", "m")
    assert parse_reading(answer(sizes), "build a tower").reader_model == ""  # no model named: none


def test_filter_of_the_answer_is_the_reading_filter():
    reading = parse_reading(answer([3], color="red", shape="lego"), "t")
    assert (reading.sketch.color, reading.sketch.shape) == ("red", "lego")
    assert (reading.filter_kind.color, reading.filter_kind.shape) == ("red", "lego")
    plain = parse_reading(answer([3]), "t")
    assert (plain.filter_kind.color, plain.filter_kind.shape) == (None, None)


def test_an_answer_that_is_not_json_is_refused_with_its_start():
    with pytest.raises(LLMReadingError) as err:
        parse_reading("a tower of four, surely", " build a tower ")
    assert str(err.value) == (
        "the LLM's reading of \"build a tower\" was refused: the answer is not JSON: 'a tower of four, surely'"
    )
    # a fenced answer is read from inside its fence
    assert parse_reading("```json\n" + answer([2]) + "\n```", "t").sketch.sizes == (2,)


@pytest.mark.parametrize(
    "data, field",
    [
        ({"structure": {"concept": "tower", "sizes": [3], "height": 3}}, "structure.height"),
        ({"structure": {"concept": "tower", "sizes": [3]}, "why": "because"}, "why"),
        ({"structure": {"concept": "Tower!", "sizes": [3]}}, "structure.concept"),
        ({"structure": {"concept": "tower", "sizes": [1, 2, 3, 4]}}, "structure.sizes"),
        ({"structure": {"concept": "tower", "sizes": [3], "shape": "sphere"}}, "structure.shape"),
    ],
)
def test_an_answer_outside_the_schema_is_refused_naming_the_field(data, field):
    with pytest.raises(LLMReadingError, match="was refused: field " + re.escape(field) + r"\b"):
        parse_reading(json.dumps(data), "t")


def test_a_bad_constraint_is_refused_with_the_reading_head():
    bad = {
        "structure": {"concept": "tower", "sizes": [3]},
        "constraints": [{"kind": "levitating", "args": {}}],
    }
    with pytest.raises(LLMReadingError, match=r'^the LLM\'s reading of "t" was refused: .*levitating'):
        parse_reading(json.dumps(bad), "t")


@pytest.mark.parametrize("text", TEXTS)
def test_reading_json_reads_back_to_the_same_reading(text):
    reading = read_instruction(text)
    data = reading_json(reading)
    back = parse_reading(json.dumps(data), text)
    assert (back.sketch, back.constraints) == (reading.sketch, reading.constraints)
    s = data["structure"]
    assert isinstance(s, dict) and set(s) == {"concept", "sizes", "color", "shape"}
    assert s["color"] == (None if reading.filter_kind.color is None else reading.filter_kind.color)
    assert [c["kind"] for c in data["constraints"]] == [c.kind for c in reading.constraints]  # type: ignore[union-attr]


def test_the_prompt_examples_are_answers_the_parser_accepts():
    system, user = reading_messages("build a tower of size 2")
    assert system == {"role": "system", "content": SYSTEM_PROMPT}
    assert user["role"] == "user"
    lines = user["content"].splitlines()
    # the fixed text, a blank line, each example and its answer, a blank line, the task
    assert lines[: len(PROMPT_HEAD) + 1] == [*PROMPT_HEAD, ""]
    assert lines[-2:] == ["", "Instruction: build a tower of size 2"]
    assert len(lines) == len(PROMPT_HEAD) + 1 + 2 * len(EXAMPLES) + 2
    examples = [
        (k, line.removeprefix("Instruction: "))
        for k, line in enumerate(lines)
        if line.startswith("Instruction: ")
    ]
    assert [t for _, t in examples[:-1]] == list(EXAMPLES)
    for k, text in examples[:-1]:
        expected = read_instruction(text)
        back = parse_reading(lines[k + 1], text)
        assert (back.sketch, back.constraints) == (expected.sketch, expected.constraints)
    kinds_line = next(line for line in lines if line.startswith("Constraint kinds: "))
    assert kinds_line == "Constraint kinds: " + ", ".join(KIND_NAMES) + "."
    assert '"shape": "cube" | "dice" | "lego" | null' in user["content"]
    assert "left, right, front, back, top, below" in user["content"]


def test_the_llm_reader_needs_a_url_and_a_model():
    make = READERS.get("llm")
    for url, model in (("", "m"), ("http://127.0.0.1:1", ""), ("", "")):
        with pytest.raises(LLMReadingError, match="needs --llm-url URL and --llm-model NAME"):
            make(ReaderOptions(llm_url=url, llm_model=model))
    assert callable(make(ReaderOptions(llm_url="http://127.0.0.1:1", llm_model="m")))


def test_a_long_answer_that_is_not_json_is_quoted_to_120_characters():
    long = "x" * 119 + "yz" + "w" * 50
    with pytest.raises(LLMReadingError) as err:
        parse_reading(long, "t")
    assert str(err.value).endswith(f"the answer is not JSON: {('x' * 119 + 'y')!r}")
