"""The generic plug-in registry: registration, lookup, and the error a user sees for a wrong name."""

import pytest

from spg.core.errors import BadInputError
from spg.core.registry import Registry, UnknownNameError


def test_register_directly_and_as_decorator_in_order():
    reg: Registry[int] = Registry("number")
    reg.register("one", 1)

    @reg.register("double")
    def double(x: int) -> int:
        return 2 * x

    assert reg.names() == ("one", "double") and list(reg) == ["one", "double"]
    assert reg.get("one") == 1 and reg.get("double") is double and double(4) == 8
    assert "one" in reg and "two" not in reg and len(reg) == 2


def test_unknown_name_lists_the_choices_and_is_bad_input():
    reg: Registry[int] = Registry("search variant")
    reg.register("a", 1)
    reg.register("b", 2)
    with pytest.raises(UnknownNameError, match=r"unknown search variant 'c' \(choose a, b\)") as err:
        reg.get("c")
    assert isinstance(err.value, BadInputError) and err.value.exit_code == 2


def test_a_name_is_registered_once():
    reg: Registry[int] = Registry("robot")
    reg.register("panda", 1)
    with pytest.raises(ValueError, match="robot 'panda' is registered twice"):
        reg.register("panda", 2)
    assert reg.get("panda") == 1
