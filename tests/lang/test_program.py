"""The language rejects everything outside its whitelist, with the line of the offence."""

import pytest

from spg.lang import ProgramError, parse_call, parse_program


@pytest.mark.parametrize(
    "body, fragment, line",
    [
        ("import os", "imports are not allowed", 1),
        ("def f(n, objects):\n    import os", "imports are not allowed", 2),
        ("def f(n, objects):\n    open('x')", "unknown function 'open'", 2),
        ("def f(n, objects):\n    __import__('os')", "dunder names", 2),
        ("def f(n, objects):\n    objects.pop()", "attribute access", 2),
        ("def f(n, objects):\n    while True:\n        pass", "`while` loops are not allowed", 2),
        ("def f(n, objects):\n    exec('1')", "unknown function 'exec'", 2),
        ("def f(n, objects):\n    eval('1')", "unknown function 'eval'", 2),
        ("def f(n, objects):\n    keep_at_head(obj=objects[0])", "subscripts", 2),
        ("def f(n, objects):\n    for i in [1, 2]:\n        pass", "range", 2),
        ("def f(n, objects):\n    k = n / 2", "use `//`", 2),
        ("def f(n, objects):\n    move_head(dir=m)", "unknown name 'm'", 2),
        ("def f(n, objects):\n    g(n, objects)", "unknown function 'g'", 2),
        ("x = 3", "only `def` concept definitions", 1),
        ("def f(n, objects):\n    return 3", "return nothing", 2),
        ("def f(n, objects):\n  keep_at_head(\n", "syntax error", None),
    ],
)
def test_rejected_with_reason_and_line(body, fragment, line):
    with pytest.raises(ProgramError) as info:
        parse_program(body, source="bad.py")
    assert fragment in str(info.value)
    if line is not None:
        assert info.value.line == line
        assert f"bad.py, line {line}" in str(info.value)


def test_accepts_the_paper_style_and_keeps_source():
    text = "def tower(height, objects):\n    for i in range(height):\n        keep_at_head(obj=objects)\n        move_head(dir='top')\n"
    (c,) = parse_program(text)
    assert c.name == "tower" and c.params == ("height", "objects")
    assert "move_head(dir='top')" in c.source


def test_calls_to_known_library_concepts_are_allowed():
    text = "def stairs(n, objects):\n    for i in range(n):\n        tower(i + 1, objects)\n        move_head('right')\n"
    (c,) = parse_program(text, known_concepts={"tower"})
    assert c.calls() == {"tower"}
    with pytest.raises(ProgramError, match="unknown function 'tower'"):
        parse_program(text)


def test_call_expression_must_name_a_known_concept():
    with pytest.raises(ProgramError, match="unknown concept 'towr'"):
        parse_call("towr(3, filter('red', 'cube'))", {"tower"})
    assert parse_call("tower(3, filter('red','cube'))", {"tower"}).concept == "tower"
