"""Generalize: the top-k plans of each demonstration -> one verified program.

Candidates come from a `Proposer` (symbolic by default); each is parsed and validated, run on
every demonstration's initial scene and scored against it. The overall score is robust to one
bad demonstration of three or more (the worst one is left out of the mean). The winner is the
best robust score, then programs using all their size parameters, the better full mean, fewer
AST nodes, more library calls, and proposal order.
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from spg.core.types import Box, Plan
from spg.demos.alignment import placement_steps
from spg.demos.types import Demonstration, TaskSpec
from spg.generalize.proposer import Candidate, DemoPlans, Proposer, SymbolicProposer
from spg.generalize.verify import DemoScore, VerifyConfig, run_on_demo
from spg.lang import ConceptDef, ProgramError, parse_program


@dataclass(frozen=True)
class VerifiedProgram:
    """A candidate program with its verification scores."""

    name: str
    source: str
    params: tuple[str, ...]
    scores: tuple[float, ...]
    score: float
    mean_score: float
    plans: tuple[Plan | None, ...]
    ast_nodes: int
    library_calls: int
    uses_sizes: bool
    proposal_index: int
    details: tuple[DemoScore, ...] = field(default=(), compare=False)
    concept: ConceptDef | None = field(default=None, compare=False, repr=False)

    def sort_key(self) -> tuple[object, ...]:
        """Smaller is better: the fixed tie-breaking order."""
        return (
            -round(self.score, 6),
            not self.uses_sizes,
            -round(self.mean_score, 6),
            self.ast_nodes,
            -self.library_calls,
            self.proposal_index,
        )


@dataclass(frozen=True)
class GeneralizeResult:
    """The best verified program (if any), how many candidates were tried, and why it may fall short.

    `outliers`: demonstrations the best program does not explain (below the threshold, or clearly
    below its robust score): the ones that disagree with the majority.
    """

    best: VerifiedProgram | None
    candidates_tried: int
    candidates_valid: int
    passed: bool
    reason: str
    outliers: tuple[int, ...]
    ranked: tuple[VerifiedProgram, ...] = ()


def robust_score(scores: Sequence[float]) -> float:
    """Mean score, leaving the worst demonstration out when there are three or more."""
    if not scores:
        return 0.0
    kept = sorted(scores)[1:] if len(scores) >= 3 else list(scores)
    return sum(kept) / len(kept)


def _library_calls(concept: ConceptDef, library: Mapping[str, ConceptDef]) -> int:
    """Number of calls to library concepts in a concept's body."""
    return sum(
        isinstance(n, ast.Call)
        and isinstance(n.func, ast.Name)
        and n.func.id in library
        and n.func.id != concept.name
        for n in ast.walk(concept.node)
    )


def _uses_sizes(concept: ConceptDef) -> bool:
    """Does the body read every size parameter (is the program inductive at all)?"""
    used = {n.id for n in ast.walk(concept.node) if isinstance(n, ast.Name)}
    return all(p in used for p in concept.size_params)


def validate(source: str, name: str, library: Mapping[str, ConceptDef], index: int) -> ConceptDef | None:
    """Parse a candidate; it must define exactly `name` and only call known concepts."""
    try:
        defs = parse_program(source, source=f"<candidate {index}>", known_concepts=set(library) - {name})
    except ProgramError:
        return None
    if len(defs) != 1 or defs[0].name != name:
        return None
    return defs[0]


def verify(
    concept: ConceptDef,
    library: Mapping[str, ConceptDef],
    demos: Sequence[Demonstration],
    tasks: Sequence[TaskSpec],
    index: int = 0,
    plans: tuple[Plan | None, ...] = (),
    config: VerifyConfig = VerifyConfig(),
    steps: Sequence[list[list[Box]]] | None = None,
) -> VerifiedProgram:
    """Run a validated concept on every demonstration and score it."""
    concepts = {**library, concept.name: concept}
    steps = [placement_steps(d) for d in demos] if steps is None else steps
    details = tuple(
        run_on_demo(concepts, concept.name, t, d, config, s) for d, t, s in zip(demos, tasks, steps)
    )
    scores = tuple(s.score for s in details)
    return VerifiedProgram(
        name=concept.name,
        source=concept.source,
        params=concept.params,
        scores=scores,
        score=robust_score(scores),
        mean_score=sum(scores) / max(len(scores), 1),
        plans=plans,
        ast_nodes=sum(1 for _ in ast.walk(concept.node)),
        library_calls=_library_calls(concept, library),
        uses_sizes=_uses_sizes(concept),
        proposal_index=index,
        details=details,
        concept=concept,
    )


def generalize(
    name: str,
    demos: Sequence[Demonstration],
    plans_per_demo: Sequence[Sequence[Plan]],
    library_concepts: Mapping[str, ConceptDef],
    tasks: Sequence[TaskSpec],
    proposer: Proposer = SymbolicProposer(),
    threshold: float = 0.9,
    size_params: Sequence[str] | None = None,
    max_candidates: int = 400,
    config: VerifyConfig = VerifyConfig(),
    keep_ranked: int = 5,
    disagree_margin: float = 0.02,
) -> GeneralizeResult:
    """Propose candidate programs for `name` from the plans, verify each on the demos, keep the best."""
    if not (len(demos) == len(plans_per_demo) == len(tasks)):
        raise ValueError("generalize needs one task and one list of plans per demonstration")
    arity = len(tasks[0].sizes) if tasks else 1
    names = (
        tuple(size_params)
        if size_params
        else (("n",) if arity == 1 else tuple(f"n{i + 1}" for i in range(arity)))
    )
    bundle = [DemoPlans(d, t, tuple(p)) for d, t, p in zip(demos, tasks, plans_per_demo)]
    steps = [placement_steps(d) for d in demos]
    tried = valid = 0
    results: list[VerifiedProgram] = []
    for item in proposer.propose(name, names, bundle, library_concepts):
        if tried >= max_candidates:
            break
        cand = item if isinstance(item, Candidate) else Candidate(str(item))
        tried += 1
        concept = validate(cand.source, name, library_concepts, tried)
        if concept is None:
            continue
        valid += 1
        results.append(verify(concept, library_concepts, demos, tasks, tried, cand.plans, config, steps))
    results.sort(key=VerifiedProgram.sort_key)
    best = results[0] if results else None
    if best is None:
        return GeneralizeResult(None, tried, valid, False, "no valid candidate program was proposed", ())
    outliers = tuple(
        i for i, s in enumerate(best.scores) if s < threshold or s < best.score - disagree_margin
    )
    passed = best.score >= threshold
    reason = ""
    if not passed:
        per_demo = ", ".join(f"{s:.3f}" for s in best.scores)
        reason = (
            f"best candidate scored {best.score:.3f} < threshold {threshold} (per demonstration: {per_demo})"
        )
    return GeneralizeResult(best, tried, valid, passed, reason, outliers, tuple(results[:keep_ranked]))
