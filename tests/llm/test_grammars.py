"""The decoding constraints admit what our validators accept (so constraining never forbids a good answer)."""

from __future__ import annotations

import json
import re

import pytest

from spg.agent.reading import read_instruction
from spg.llm.grammars import SKETCH_DECODING, sketch_grammar
from spg.llm.prompts import SKETCH_EXAMPLES
from spg.llm.reading import EXAMPLES, READING_DECODING, _ReadingSchema, reading_json
from spg.world.config import COLORS, HELD_OUT_COLORS, SHAPES


def test_the_reading_schema_admits_every_reading_of_our_grammar():
    for text in EXAMPLES:
        _ReadingSchema.model_validate(reading_json(read_instruction(text)))
    assert READING_DECODING.json_schema is not None and READING_DECODING.grammar is None
    assert READING_DECODING.fields()["response_format"]["type"] == "json_object"


def test_the_sketch_grammar_names_every_known_word_and_the_example_shape():
    g = sketch_grammar()
    for word in (*COLORS, *HELD_OUT_COLORS, *SHAPES, "any"):
        assert f'"{word}"' in g
    assert SKETCH_DECODING.grammar == g and SKETCH_DECODING.max_tokens <= 64
    # the prompt's own examples have the shape the grammar's root rule spells out
    shape = re.compile(
        r"^[a-z][a-z0-9_]*\((?:[a-z][a-z0-9_]*=[1-9][0-9]?, ){1,3}objects=filter\('[a-z]+', '[a-z]+'\)\)$"
    )
    for _, call in SKETCH_EXAMPLES:
        assert shape.match(call), call


def test_no_stop_string_occurs_in_an_answer_the_prompts_show():
    """A stop string cuts the answer where the next few-shot example would begin, never inside one."""
    from spg.llm.grammars import PROGRAM_DECODING
    from spg.llm.prompts import scene_graph_messages

    readings = [json.dumps(reading_json(read_instruction(t))) for t in EXAMPLES]
    for answer in readings:
        assert not any(s in answer for s in READING_DECODING.stop)
    for _, call in SKETCH_EXAMPLES:
        assert not any(s in call for s in SKETCH_DECODING.stop)
    prompt = scene_graph_messages("row", ["length"], [], {})[-1]["content"]
    example = prompt.split("```python\n", 1)[1].split("```", 1)[0]  # the prompt's example function
    assert example.startswith("def placing_all_right") and not any(
        s in example for s in PROGRAM_DECODING.stop
    )
    # and each one does end the text a model runs on with: the next example's first line
    assert any(("x\n" + "Instruction: build a row").startswith("x" + s) for s in READING_DECODING.stop)
    assert any(("c\n# instruction: t").startswith("c" + s) for s in SKETCH_DECODING.stop)
    assert any(("f\nCurrent task:- t").startswith("f" + s) for s in PROGRAM_DECODING.stop)


def test_grammars_compile_in_llama_cpp():
    llama_grammar = pytest.importorskip("llama_cpp.llama_grammar")
    import json

    llama_grammar.LlamaGrammar.from_string(sketch_grammar(), verbose=False)
    llama_grammar.LlamaGrammar.from_json_schema(json.dumps(READING_DECODING.json_schema), verbose=False)
