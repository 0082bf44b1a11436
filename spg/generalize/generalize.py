"""Generalize: the top-k plans of each demonstration -> one verified program.

Candidates come from a `Proposer` (symbolic by default); each is parsed and validated, run on
every demonstration's initial scene and scored against it. Verification is strict: a program
explains the demonstrations only if it reproduces every one of them — the same number of blocks
and a score at or above the threshold — except at most `allow_outliers` of them, which are
then named. Its score is the mean over the demonstrations it reproduces. Among the programs
that explain the demonstrations the winner has the best score, then uses all its size
parameters, then has the shortest description (fewest AST nodes), more library calls, and
comes first in proposal order; it must also pass the generalisation guard
(`spg.generalize.guard`: it executes, stands and grows at sizes 1 … largest + 3).
"""

from __future__ import annotations

import ast
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from spg.core.types import Box, Plan
from spg.generalize.guard import GuardConfig, GuardReport, check_generalisation
from spg.generalize.proposer import Candidate, DemoPlans, Proposer, SymbolicProposer
from spg.generalize.verify import DemoScore, VerifyConfig, run_on_demo
from spg.ground.alignment import placement_steps
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef, ProgramError, parse_program


@dataclass(frozen=True)
class VerifiedProgram:
    """A candidate program with its verification scores.

    `scores`: per demonstration; `failing`: the demonstrations it does not reproduce (fewer or
    more blocks than shown, or a score below the threshold); `score`: the mean over the others;
    `explains`: at most the allowed number of demonstrations fail.
    """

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
    failing: tuple[int, ...] = ()
    explains: bool = False

    def sort_key(self) -> tuple[bool, int, float, bool, float, int, int, int]:
        """Smaller is better: the fixed tie-breaking order."""
        return (
            not self.explains,
            len(self.failing),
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

    `outliers`: demonstrations the best program does not reproduce (when `passed`, at most the
    allowed number; on a refusal, the demonstrations that contradict the best program).
    `guard`: the generalisation guard's report on the best program (what it builds at sizes
    nobody demonstrated); `rejected_by_guard`: programs that explained the demonstrations but
    failed the guard.
    """

    best: VerifiedProgram | None
    candidates_tried: int
    candidates_valid: int
    passed: bool
    reason: str
    outliers: tuple[int, ...]
    ranked: tuple[VerifiedProgram, ...] = ()
    guard: GuardReport | None = None
    rejected_by_guard: int = 0


def reproduced(detail: DemoScore, threshold: float) -> bool:
    """Does one execution reproduce one demonstration: as many blocks, score at or above threshold?"""
    return not detail.error and detail.placed == detail.expected and detail.score >= threshold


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
    threshold: float = 0.9,
    allow_outliers: int = 0,
) -> VerifiedProgram:
    """Run a validated concept on every demonstration and score it.

    `threshold`: the score (0-1) a demonstration needs to count as reproduced;
    `allow_outliers`: how many demonstrations may fail and the program still explain them.
    """
    concepts = {**library, concept.name: concept}
    steps = [placement_steps(d) for d in demos] if steps is None else steps
    details = tuple(
        run_on_demo(concepts, concept.name, t, d, config, s) for d, t, s in zip(demos, tasks, steps)
    )
    scores = tuple(s.score for s in details)
    failing = tuple(i for i, d in enumerate(details) if not reproduced(d, threshold))
    kept = [s for i, s in enumerate(scores) if i not in failing] or list(scores)
    return VerifiedProgram(
        name=concept.name,
        source=concept.source,
        params=concept.params,
        scores=scores,
        score=sum(kept) / max(len(kept), 1),
        mean_score=sum(scores) / max(len(scores), 1),
        plans=plans,
        ast_nodes=sum(1 for _ in ast.walk(concept.node)),
        library_calls=_library_calls(concept, library),
        uses_sizes=_uses_sizes(concept),
        proposal_index=index,
        details=details,
        concept=concept,
        failing=failing,
        explains=len(failing) <= allow_outliers and len(failing) < len(details),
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
    allow_outliers: int = 0,
    guard: GuardConfig | None = GuardConfig(),
) -> GeneralizeResult:
    """Propose candidate programs for `name` from the plans, verify each on the demos, keep the best.

    `threshold`: the score (0-1) each demonstration must reach; `allow_outliers`: how many
    demonstrations may disagree with the accepted program; `guard`: the generalisation guard
    (None skips it); `max_candidates`: proposals verified at most; `keep_ranked`: how many of
    the best programs the result lists.
    """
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
        results.append(
            verify(
                concept,
                library_concepts,
                demos,
                tasks,
                tried,
                cand.plans,
                config,
                steps,
                threshold,
                allow_outliers,
            )
        )
    results.sort(key=VerifiedProgram.sort_key)
    if not results:
        return GeneralizeResult(None, tried, valid, False, "no valid candidate program was proposed", ())
    seen = [tuple(t.sizes) for t in tasks]
    rejected = 0
    first_report: GuardReport | None = None
    for cand_program in results:
        if not cand_program.explains:
            break
        if guard is None or cand_program.concept is None:
            return GeneralizeResult(
                cand_program, tried, valid, True, "", cand_program.failing, tuple(results[:keep_ranked])
            )
        report = check_generalisation(cand_program.concept, library_concepts, seen, guard)
        if report.ok:
            return GeneralizeResult(
                cand_program,
                tried,
                valid,
                True,
                "",
                cand_program.failing,
                tuple(results[:keep_ranked]),
                report,
                rejected,
            )
        rejected += 1
        first_report = first_report or report
    best = results[0]
    if best.explains and first_report is not None:
        which = (
            "1 program reproduces the demonstrations but does not"
            if rejected == 1
            else f"{rejected} programs reproduce the demonstrations but do not"
        )
        reason = f"{which} generalise to sizes nobody demonstrated (the best one at {first_report.reason})"
        return GeneralizeResult(
            best, tried, valid, False, reason, (), tuple(results[:keep_ranked]), first_report, rejected
        )
    per_demo = ", ".join(
        f"{d.score:.3f} ({d.placed} of {d.expected} blocks{', ' + d.error if d.error else ''})"
        for d in best.details
    )
    reason = (
        f"the best program reproduces {len(best.scores) - len(best.failing)} of {len(best.scores)} "
        f"demonstrations (per demonstration: {per_demo})"
    )
    return GeneralizeResult(
        best, tried, valid, False, reason, best.failing, tuple(results[:keep_ranked]), None, rejected
    )
