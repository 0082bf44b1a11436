"""Generalize: the top-k plans of each demonstration -> one verified program.

Candidates come from a `Proposer` (symbolic by default); each is parsed and validated, then run
on every demonstration's initial scene and compared with it block for block
(`spg.generalize.verify`): a demonstration is reproduced when the program's blocks fill exactly
the cells of its final structure (after snapping), all standing. A program explains the
demonstrations when it reproduces every one of them except at most `allow_outliers`, which are
then named. Among the programs that explain the demonstrations and pass the generalisation
guard (`spg.generalize.guard`) the winner reproduces the most demonstrations, uses all its size
parameters, has the shortest description (`spg.generalize.length`), then more library calls,
then comes first in proposal order. A rival that explains the same demonstrations with a
description at most `ambiguity_margin` longer and builds something else at a size nobody
demonstrated makes the result ambiguous: it is refused, naming the sizes that would tell the
two apart. The box similarity (`DemoScore.score`) is a diagnostic; `threshold` is only a floor
on it (it can refuse a demonstration whose cells agree, never accept one whose cells differ).
"""

from __future__ import annotations

import ast
import itertools
from dataclasses import dataclass, field
from typing import Mapping, Sequence

from spg.core.types import Plan
from spg.generalize.guard import GuardConfig, GuardReport, check_generalisation
from spg.generalize.length import description_length
from spg.generalize.proposer import Candidate, DemoPlans, Proposer, SymbolicProposer
from spg.generalize.verify import DemoCells, DemoScore, VerifyConfig, demo_cells, run_on_demo
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef, ProgramError, parse_program

MAX_GUARDED = 60  # programs the guard runs on at most while looking for one to accept or name


@dataclass(frozen=True)
class VerifiedProgram:
    """A candidate program with what it reproduced.

    `details`: per demonstration, what the program did there (block for block); `failing`: the
    demonstrations it does not reproduce; `scores`: the box-similarity diagnostic per
    demonstration, `score` its mean over the reproduced ones and `mean_score` over all;
    `explains`: at most the allowed number of demonstrations fail; `length`: the description
    length (`spg.generalize.length`).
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
    length: float = 0.0

    def sort_key(self) -> tuple[bool, int, bool, float, int, int, int]:
        """Smaller is better: the fixed tie-breaking order."""
        return (
            not self.explains,
            len(self.failing),
            not self.uses_sizes,
            self.length,
            self.ast_nodes,
            -self.library_calls,
            self.proposal_index,
        )

    @property
    def in_other_order(self) -> tuple[int, ...]:
        """Reproduced demonstrations whose blocks were placed in another order than the program's."""
        return tuple(i for i, d in enumerate(self.details) if i not in self.failing and not d.in_order)


@dataclass(frozen=True)
class GeneralizeResult:
    """The best verified program (if any), how many candidates were tried, and why it may fall short.

    `outliers`: demonstrations the best program does not reproduce (when `passed`, at most the
    allowed number; on a refusal, those that the program reproducing the most demonstrations —
    the one `allow_outliers` would keep — fails to reproduce). `guard`: the generalisation
    guard's report on the best program; `rejected_by_guard`: programs that explained the
    demonstrations but failed the guard; `rival`: on an ambiguous result, the other program.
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
    rival: VerifiedProgram | None = None


def reproduced(detail: DemoScore, threshold: float) -> bool:
    """Does one execution reproduce one demonstration: every block in its cell (and the similarity floor)?"""
    return detail.reproduced and detail.score >= threshold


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
    shown: Sequence[DemoCells] | None = None,
    threshold: float = 0.9,
    allow_outliers: int = 0,
) -> VerifiedProgram:
    """Run a validated concept on every demonstration and compare it block for block.

    `threshold`: the floor on the similarity diagnostic; `allow_outliers`: how many
    demonstrations may fail and the program still explain them.
    """
    concepts = {**library, concept.name: concept}
    shown = [demo_cells(d, config.world) for d in demos] if shown is None else shown
    details = tuple(
        run_on_demo(concepts, concept.name, t, d, config, s) for d, t, s in zip(demos, tasks, shown)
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
        length=description_length(concept),
    )


@dataclass
class _Guarded:
    """Guard reports computed so far (each program is guarded at most once)."""

    library: Mapping[str, ConceptDef]
    seen: list[tuple[int, ...]]
    config: GuardConfig | None
    reports: dict[int, GuardReport] = field(default_factory=dict)

    def report(self, p: VerifiedProgram) -> GuardReport:
        """The guard's report on a program (always ok without a guard)."""
        if self.config is None or p.concept is None:
            return GuardReport(True, "", ())
        if p.proposal_index not in self.reports:
            self.reports[p.proposal_index] = check_generalisation(
                p.concept, self.library, self.seen, self.config
            )
        return self.reports[p.proposal_index]


def _disagreement(a: GuardReport, b: GuardReport, params: Sequence[str]) -> list[tuple[str, str]]:
    """Sizes nobody demonstrated where two programs build different cells, smallest first:
    (`w=1, h=5`, `5 blocks against 4`)."""
    theirs = {x.sizes: x for x in b.builds}
    out = []
    for x in sorted(a.unseen, key=lambda s: (sum(s.sizes), s.sizes)):
        y = theirs.get(x.sizes)
        if y is not None and y.cells != x.cells:
            where = ", ".join(f"{p}={s}" for p, s in zip(params, x.sizes))
            out.append((where, f"{x.blocks} blocks against {y.blocks}"))
    return out


def _verify_all(
    cands: Sequence[tuple[int, Candidate]],
    name: str,
    library: Mapping[str, ConceptDef],
    demos: Sequence[Demonstration],
    tasks: Sequence[TaskSpec],
    config: VerifyConfig,
    shown: Sequence[DemoCells],
    threshold: float,
    allow_outliers: int,
) -> tuple[list[VerifiedProgram], int]:
    """Validate and verify candidates (numbered by proposal): the verified programs and how many were valid."""
    out = []
    for index, cand in cands:
        concept = validate(cand.source, name, library, index)
        if concept is not None:
            out.append(
                verify(
                    concept,
                    library,
                    demos,
                    tasks,
                    index,
                    cand.plans,
                    config,
                    shown,
                    threshold,
                    allow_outliers,
                )
            )
    return out, len(out)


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
    ambiguity_margin: float = 1.0,
) -> GeneralizeResult:
    """Propose candidate programs for `name` from the plans, verify each on the demos, keep the best.

    `threshold`: the floor on each reproduced demonstration's similarity diagnostic;
    `allow_outliers`: how many demonstrations may disagree with the accepted program; `guard`:
    the generalisation guard (None skips it, and the ambiguity check with it);
    `max_candidates`: proposals verified at most; `keep_ranked`: how many of the best programs
    the result lists; `ambiguity_margin`: how much longer a disagreeing rival may be and still
    make the result ambiguous. Candidates fitted to a single demonstration of several are
    verified only when no other candidate explains the demonstrations.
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
    shown = [demo_cells(d, config.world) for d in demos]
    proposals: list[tuple[int, Candidate]] = []
    for item in proposer.propose(name, names, bundle, library_concepts):
        if len(proposals) >= max_candidates:
            break
        proposals.append((len(proposals) + 1, item if isinstance(item, Candidate) else Candidate(str(item))))
    tried = len(proposals)
    single = [p for p in proposals if len(demos) > 1 and len(p[1].fitted_demos) == 1]
    first = [p for p in proposals if p not in single]
    args = (name, library_concepts, demos, tasks, config, shown, threshold, allow_outliers)
    results, valid = _verify_all(first, *args)
    if single and not any(r.explains for r in results):
        more, more_valid = _verify_all(single, *args)
        results, valid = results + more, valid + more_valid
    results.sort(key=VerifiedProgram.sort_key)
    if not results:
        return GeneralizeResult(None, tried, valid, False, "no valid candidate program was proposed", ())
    ranked = tuple(results[:keep_ranked])
    guarded = _Guarded(library_concepts, [tuple(t.sizes) for t in tasks], guard)
    rejected = 0
    first_report: GuardReport | None = None
    for k, program in enumerate(results[:MAX_GUARDED]):
        if not program.explains:
            break
        report = guarded.report(program)
        if not report.ok:
            rejected += 1
            first_report = first_report or report
            continue
        rival = _rival(program, results[k + 1 : MAX_GUARDED], guarded, ambiguity_margin, guard is not None)
        if rival is not None:
            other, sizes = rival
            reason = (
                "two programs reproduce the same demonstrations with descriptions of similar length "
                f"({program.length:g} and {other.length:g}) but build different structures at sizes "
                f"nobody demonstrated: {'; '.join(f'{w} ({t})' for w, t in sizes[:3])}; "
                f"demonstrate {name} at {sizes[0][0]} to tell them apart"
            )
            return GeneralizeResult(
                program, tried, valid, False, reason, program.failing, ranked, report, rejected, other
            )
        return GeneralizeResult(program, tried, valid, True, "", program.failing, ranked, report, rejected)
    if results[0].explains and first_report is not None:
        which = (
            "1 program reproduces the demonstrations but does not"
            if rejected == 1
            else f"{rejected} programs reproduce the demonstrations but do not"
        )
        reason = f"{which} generalise to sizes nobody demonstrated (the best one at {first_report.reason})"
        reason += _unvaried(name, results[0], first_report, [tuple(t.sizes) for t in tasks])
        return GeneralizeResult(results[0], tried, valid, False, reason, (), ranked, first_report, rejected)
    keeper = next(
        (p for p in results[:MAX_GUARDED] if len(p.failing) < len(p.details) and guarded.report(p).ok),
        results[0],
    )
    reason = (
        f"the program that reproduces the most demonstrations reproduces "
        f"{len(keeper.details) - len(keeper.failing)} of {len(keeper.details)}"
    )
    return GeneralizeResult(keeper, tried, valid, False, reason, keeper.failing, ranked, None, rejected)


def _unvaried(name: str, best: VerifiedProgram, report: GuardReport, seen: Sequence[tuple[int, ...]]) -> str:
    """When a size argument has one value in every demonstration, a count fixed at that value
    reproduces them as well as a loop over that argument: say so, and ask for a demonstration at
    another value (one below, or 2 for 1) with the other sizes of the smallest demonstration,
    naming what the best program builds there. Two arguments equal in every demonstration cannot
    be told apart either: ask for the smallest demonstration with the second one larger by one."""
    params = best.params[: len(seen[0])]
    low = min(seen)
    built = {b.sizes: b.blocks for b in report.builds}  # the guard ran every pair up to max + 2
    for a, param in enumerate(params):
        (v, *more) = {s[a] for s in seen}
        if more:
            continue
        ask = tuple(x if i != a else (v - 1 if v > 1 else 2) for i, x in enumerate(low))
        where = ", ".join(f"{p}={x}" for p, x in zip(params, ask))
        return (
            f"; every demonstration has {param}={v}, so nothing tells a count of {v} from a count "
            f"that follows {param}: demonstrate {name} at {where} (the best program builds "
            f"{built[ask]} blocks there)"
        )
    for a, b in itertools.combinations(range(len(params)), 2):
        if all(s[a] == s[b] for s in seen):
            where = ", ".join(f"{p}={x + (i == b)}" for i, (p, x) in enumerate(zip(params, low)))
            return (
                f"; every demonstration has {params[a]} = {params[b]}, so nothing tells one from the "
                f"other: demonstrate {name} at {where}"
            )
    return ""


def _rival(
    best: VerifiedProgram,
    others: Sequence[VerifiedProgram],
    guarded: _Guarded,
    margin: float,
    enabled: bool,
) -> tuple[VerifiedProgram, list[tuple[str, str]]] | None:
    """A program explaining as much as `best`, about as short, passing the guard, that builds differently."""
    if not enabled or best.concept is None:
        return None
    mine = guarded.report(best)
    for other in others:
        if len(other.failing) != len(best.failing) or other.length > best.length + margin:
            continue
        if not other.explains or other.uses_sizes != best.uses_sizes:
            continue
        theirs = guarded.report(other)
        if not theirs.ok:
            continue
        sizes = _disagreement(mine, theirs, best.concept.size_params)
        if sizes:
            return other, sizes
    return None
