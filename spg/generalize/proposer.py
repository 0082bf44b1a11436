"""Candidate proposers: plans of several demonstrations -> candidate programs (SPG source text).

A proposer only proposes; `spg.generalize.generalize` validates and verifies every candidate by
execution, so an LLM backend can plug in behind the same `Proposer` protocol.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field
from typing import Callable, Iterator, Mapping, Protocol, Sequence

from spg.core.registry import Registry
from spg.core.types import Plan
from spg.generalize.emit import EmitError, emit
from spg.generalize.fit import Sizes, generalise
from spg.generalize.forms import Form, compressions, form_shape, library_calls, size
from spg.generalize.tokens import canonical_tokens, token_variants, unit_concepts
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef


@dataclass(frozen=True)
class DemoPlans:
    """One demonstration, its grounded sketch (task: sizes, colour, shape) and its top-k plans."""

    demo: Demonstration | None
    task: TaskSpec
    plans: tuple[Plan, ...]


@dataclass(frozen=True)
class Candidate:
    """A proposed program and where it came from (the plan used per demonstration, or None)."""

    source: str
    plans: tuple[Plan | None, ...] = ()
    fitted_demos: tuple[int, ...] = ()


class Proposer(Protocol):
    """Anything that turns demonstrations with plans into candidate programs."""

    def propose(
        self,
        sketch_name: str,
        size_param_names: Sequence[str],
        demos_with_plans: Sequence[DemoPlans],
        library: Mapping[str, ConceptDef],
    ) -> Iterator[Candidate | str]:
        """Candidate programs `def sketch_name(sizes..., objects)`, most promising first."""
        ...


FormTable = dict[tuple[object, ...], list[tuple[int, Form]]]


@dataclass(frozen=True)
class SymbolicProposer:
    """Loop induction over canonical plan tokens, aligned across demonstrations, affine in the sizes."""

    max_forms: int = 48
    max_per_shape: int = 3
    leave_one_out: bool = True
    edge: float = 0.05

    def forms(self, plans: Sequence[Plan], units: frozenset[str]) -> FormTable:
        """Compressions of every plan of one demonstration, grouped by shape (plan rank kept)."""
        table: FormTable = {}
        for rank, plan in enumerate(plans):
            for tokens in token_variants(canonical_tokens(plan), units):
                for form in compressions(tokens, self.max_forms):
                    entries = table.setdefault(form_shape(form), [])
                    if all(f != form for _, f in entries):
                        entries.append((rank, form))
        return table

    def subsets(self, m: int) -> list[tuple[int, ...]]:
        """Demonstration subsets to fit: all of them, then (m >= 3) every one left out in turn."""
        out = [tuple(range(m))]
        if self.leave_one_out and m >= 3:
            out += [tuple(d for d in range(m) if d != drop) for drop in reversed(range(m))]
        return out

    def propose(
        self,
        sketch_name: str,
        size_param_names: Sequence[str],
        demos_with_plans: Sequence[DemoPlans],
        library: Mapping[str, ConceptDef],
    ) -> Iterator[Candidate]:
        """Candidates ordered by: fitted to all demonstrations, fewer nodes, more library calls, plan rank."""
        if not demos_with_plans:
            return
        units = unit_concepts(library, self.edge)
        tables = [self.forms(dp.plans, units) for dp in demos_with_plans]
        sizes: list[Sizes] = [tuple(dp.task.sizes) for dp in demos_with_plans]
        found: list[tuple[tuple[object, ...], str, tuple[Plan | None, ...], tuple[int, ...]]] = []
        for si, subset in enumerate(self.subsets(len(demos_with_plans))):
            common = set.intersection(*(set(tables[d]) for d in subset))
            seen_sizes = [sizes[d] for d in subset]
            for shp in sorted(common, key=repr):
                lists = [tables[d][shp][: self.max_per_shape] for d in subset]
                for combo in itertools.product(*lists):
                    general = generalise([f for _, f in combo], seen_sizes)
                    if general is None:
                        continue
                    try:
                        source = emit(sketch_name, size_param_names, general, seen_sizes)
                    except EmitError:
                        continue
                    key = (si > 0, size(general), -library_calls(general), sum(r for r, _ in combo), si)
                    used: list[Plan | None] = [None] * len(demos_with_plans)
                    for d, (rank, _) in zip(subset, combo):
                        used[d] = demos_with_plans[d].plans[rank]
                    found.append((key, source, tuple(used), subset))
        found.sort(key=lambda x: x[0])
        emitted: set[str] = set()
        for _, source, chosen, subset in found:
            if source not in emitted:
                emitted.add(source)
                yield Candidate(source, chosen, subset)


@dataclass(frozen=True)
class ProposerOptions:
    """What a proposer's factory may be told.

    edge: block edge (m) of the demonstrations. llm_url / llm_model: the endpoint and model name
    of an LLM proposer (None for the offline ones). attempts: answers an LLM proposer asks for;
    log: where it reports refused answers.
    """

    edge: float = 0.05
    llm_url: str | None = None
    llm_model: str | None = None
    attempts: int = 1
    log: Callable[[str], None] = field(default=lambda m: None, compare=False)


ProposerFactory = Callable[[ProposerOptions], Proposer]
PROPOSERS: Registry[ProposerFactory] = Registry("proposer")


@PROPOSERS.register("symbolic")
def symbolic_proposer(options: ProposerOptions) -> Proposer:
    """The offline default: loop induction over plan tokens, affine in the sizes."""
    return SymbolicProposer(edge=options.edge)
