"""The part of a large library that a concept's plans can use, for generalisation and verification.

Generalize turns plans into programs and runs them: it needs the concepts the plans call and
what those call, not the library's other 10 000 concepts (which it would otherwise execute or
index one by one: spg.generalize.tokens.unit_concepts). `planning_scope` is the concepts offered
to any demonstration's search, plus those the plans use, closed under calls, in library order.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from spg.core.types import MakeConcept
from spg.lang import ConceptDef
from spg.plan.api import PlanResult
from spg.plan.relevance import FAMILIES


def planning_scope(
    concepts: Mapping[str, ConceptDef], results: Sequence[PlanResult]
) -> dict[str, ConceptDef]:
    """The concepts the searches were offered or the plans call, with their callees (library order)."""
    todo = [n for r in results for n in r.offered]
    todo += [a.concept for r in results for p in r.plans for a in p.actions if isinstance(a, MakeConcept)]
    keep: set[str] = set()
    while todo:
        name = todo.pop()
        if name in keep or name not in concepts:
            continue
        keep.add(name)
        todo.extend(concepts[name].calls())
    return {n: c for n, c in concepts.items() if n in keep}


def next_family(results: Sequence[PlanResult], family: str) -> str | None:
    """The macro family to search with next when these plans did not generalise (None: no other).

    Only when some search's budget chose among more fitting macros (otherwise every family
    offers the same macros and a second search would find the same plans).
    """
    if not any(r.macros_cut for r in results) or family not in FAMILIES:
        return None
    i = FAMILIES.index(family) + 1
    return FAMILIES[i] if i < len(FAMILIES) else None
