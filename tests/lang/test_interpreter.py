"""Interpreter semantics: head restored after calls, sets consumed, limits enforced."""

import pytest

from spg.concepts import paper_concepts
from spg.lang import ExecutionError, Interpreter, InterpreterConfig, parse_call, parse_program
from spg.lang.builder import ObjectInfo
from spg.world.lattice import LatticeBuilder


def run(text_or_concepts, call, n_objects=50, config=InterpreterConfig()):
    concepts = (
        text_or_concepts
        if isinstance(text_or_concepts, dict)
        else {c.name: c for c in parse_program(text_or_concepts)}
    )
    b = LatticeBuilder.unlimited(0.05, n_objects)
    Interpreter(concepts, b, config).run(parse_call(call, concepts))
    return b.order


def test_call_restores_head_and_shares_the_object_set():
    text = (
        "def dot(n, objects):\n    move_head('right')\n    move_head('right')\n    keep_at_head(objects)\n"
        "def two(n, objects):\n    dot(1, objects)\n    keep_at_head(objects)\n"
    )
    # dot moves the head two cells right, places; after the call the head is back at 0.
    assert run(text, "two(1, filter())") == [(2, 0, 0), (0, 0, 0)]


def test_first_parameter_binds_by_any_keyword():
    cs = paper_concepts()
    assert run(cs, "column(size=2, objects=filter())") == [(0, 0, 0), (0, -1, 0)]
    assert run(cs, "inverted_row(num=2, objects=filter())") == [(0, 0, 0), (-1, 0, 0)]


def test_filter_selects_by_colour_and_shape_in_scene_order():
    objs = [ObjectInfo(7, "red", "cube"), ObjectInfo(3, "blue", "cube"), ObjectInfo(5, "red", "dice")]
    b = LatticeBuilder(objs, {}, (0.0, 0.0, 0.025), 0.05)
    cs = paper_concepts()
    trace = Interpreter(cs, b).run(parse_call("row(2, filter('red', 'any'))", cs))
    assert [p.object_id for p in trace.placements] == [7, 5]


def test_empty_object_set_is_a_clear_error():
    cs = paper_concepts()
    with pytest.raises(ExecutionError, match="object set is empty"):
        run(cs, "tower(5, filter())", n_objects=3)


def test_runaway_loop_hits_the_step_limit():
    text = "def spin(n, objects):\n    for i in range(n * 1000000):\n        move_head('right')\n"
    with pytest.raises(ExecutionError, match="step limit of 5000 exceeded"):
        run(text, "spin(1000, filter())", config=InterpreterConfig(max_steps=5000))


def test_unbounded_recursion_is_stopped():
    text = "def deep(n, objects):\n    keep_at_head(objects)\n    move_head('top')\n    deep(n, objects)\n"
    with pytest.raises(ExecutionError, match="recursion deeper than 8"):
        run(text, "deep(1, filter())", n_objects=100, config=InterpreterConfig(max_depth=8))


def test_inductive_recursion_works():
    text = (
        "def stairs(n, objects):\n    if n > 0:\n        stairs(n - 1, objects)\n"
        "        for _ in range(n - 1):\n            move_head('right')\n        tower(n, objects)\n"
    )
    cs = {**paper_concepts(), **{c.name: c for c in parse_program(text, known_concepts=paper_concepts())}}
    assert sorted(run(cs, "stairs(3, filter())")) == sorted(run(cs, "staircase(3, filter())"))


def test_reset_on_empty_stack_and_store_reset_roundtrip():
    text = "def f(n, objects):\n    store_head()\n    move_head('back')\n    reset_head()\n    keep_at_head(objects)\n"
    assert run(text, "f(1, filter())") == [(0, 0, 0)]
    with pytest.raises(ExecutionError, match="empty head stack"):
        run("def g(n, objects):\n    reset_head()\n", "g(1, filter())")
