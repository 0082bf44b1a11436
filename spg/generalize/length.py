"""Description length of a program: among programs that reproduce the demonstrations, the simplest wins.

Counted on the parsed body (never executed), in units of one statement:

- every statement costs 1 (a loop or an `if` counts once, plus its body);
- every integer literal costs log2(1 + |c|) / 4, so small coefficients are cheaper than large
  ones (`n + 1` < `2 * n + 3`);
- a loop over a constant count (`for _ in range(3)`) whose body places blocks costs 2 more:
  it repeats a fixed number of times whatever the sizes, which is how a fit to a few
  demonstrations overfits (a loop over a size generalises; a constant one only repeats what it saw).
  Constant loops of bare head moves (how long shifts are written) are not charged.
"""

from __future__ import annotations

import ast
import math

from spg.lang import ConceptDef
from spg.lang.primitives import planned_primitives

LITERAL_WEIGHT = 0.25
CONSTANT_LOOP = 2.0


def _non_placing() -> frozenset[str]:
    """The head primitives: planned primitives whose row says they place nothing (move/store/reset)."""
    return frozenset(p.name for p in planned_primitives() if p.planning is not None and not p.planning.places)


def _places(body: list[ast.stmt]) -> bool:
    """Does a statement list call anything but the head primitives (so it may place blocks)?"""
    non_placing = _non_placing()
    for node in ast.walk(ast.Module(body=body, type_ignores=[])):
        if isinstance(node, ast.Call) and not (
            isinstance(node.func, ast.Name) and node.func.id in non_placing
        ):
            if not (isinstance(node.func, ast.Name) and node.func.id == "range"):
                return True
    return False


def _constant_count(loop: ast.For) -> bool:
    """Is the loop `for _ in range(K)` with a literal K?"""
    it = loop.iter
    return (
        isinstance(it, ast.Call)
        and isinstance(it.func, ast.Name)
        and it.func.id == "range"
        and len(it.args) == 1
        and isinstance(it.args[0], ast.Constant)
    )


def description_length(concept: ConceptDef) -> float:
    """Statements + literal costs + constant-loop penalties of the concept's body (see the module)."""
    total = 0.0
    for node in ast.walk(concept.node):
        if node is concept.node:
            continue
        if isinstance(node, ast.stmt):
            total += 1.0
        if (
            isinstance(node, ast.Constant)
            and isinstance(node.value, int)
            and not isinstance(node.value, bool)
        ):
            total += LITERAL_WEIGHT * math.log2(1 + abs(node.value))
        if isinstance(node, ast.For) and _constant_count(node) and _places(node.body):
            total += CONSTANT_LOOP
    return round(total, 6)
