"""Learn one concept: Sketch each demonstration, Plan over the library, Generalize to a program."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Sequence

from spg.core.errors import SpgError
from spg.demos.snap import snap_to_lattice
from spg.generalize import GeneralizeResult, GuardConfig, SymbolicProposer, VerifiedProgram, generalize
from spg.ground.demonstration import Demonstration
from spg.lang.program import program_name
from spg.library.store import Library, LibraryEntry, Provenance, now_iso
from spg.plan.api import PlanConfig, PlanResult, plan_demonstration
from spg.plan.macros import MacroTable
from spg.sketch.parser import parse_instruction
from spg.sketch.types import Sketch

if TYPE_CHECKING:
    from spg.generalize.proposer import Proposer


Sketcher = Callable[[str], Sketch]


class LearningError(SpgError):
    """A concept could not be learned (inconsistent demos, low verification score ...)."""


@dataclass(frozen=True)
class LearnConfig:
    """How to learn one concept.

    `threshold`: the verification score (0-1) every demonstration must reach;
    `allow_outliers`: how many demonstrations may disagree with the stored program (they are
    named); `snap`: match observed boxes to the nearest lattice cell before planning and
    verification (robust to box jitter below half an edge); `guard`: the generalisation guard
    (sizes 1 … largest demonstrated + `guard.beyond`), None to skip it.
    """

    plan: PlanConfig = field(default_factory=PlanConfig)
    threshold: float = 0.9
    allow_outliers: int = 0
    snap: bool = True
    guard: GuardConfig | None = field(default_factory=GuardConfig)
    proposer: Proposer | None = (
        None  # None: the symbolic proposer (choices: spg.generalize.proposer.PROPOSERS)
    )
    proposer_name: str = ""
    sketcher: Sketcher | None = None
    sketcher_name: str = "grammar"
    llm_model: str = ""


@dataclass(frozen=True)
class LearnOutcome:
    """A learned concept with its evidence."""

    entry: LibraryEntry
    score: float
    plans: tuple[PlanResult, ...]
    candidates_tried: int
    seconds: float
    outliers: tuple[str, ...] = ()
    scores: tuple[float, ...] = ()
    unseen: tuple[str, ...] = ()


def sketches_of(
    demos: Sequence[Demonstration], sources: Sequence[str], sketcher: Sketcher | None = None
) -> list[Sketch]:
    """Read every demonstration's instruction (with `sketcher`, else our grammar); all must name the
    same concept. A refused reading is a LearningError naming the demonstration."""
    from spg.sketch.types import SketchError

    read = sketcher or parse_instruction
    sketches = []
    for demo, src in zip(demos, sources):
        try:
            sketches.append(read(demo.instruction))
        except SketchError as err:
            raise LearningError(f"{src}: field instruction: {err}") from None
    names = {s.concept for s in sketches}
    if len(names) != 1:
        pairs = ", ".join(f"{src}: {s.concept}" for src, s in zip(sources, sketches))
        raise LearningError(f"the demonstrations name different concepts ({pairs})")
    return sketches


@dataclass(frozen=True)
class Attempt:
    """One try at a concept: the plans of every demonstration and what Generalize made of them."""

    name: str
    plans: tuple[PlanResult, ...]
    result: GeneralizeResult

    @property
    def expansions(self) -> int:
        """MCTS expansions spent over all demonstrations."""
        return sum(p.expansions for p in self.plans)

    def passed(self, threshold: float) -> bool:
        """A verified program explains the demonstrations (strictly) and passed the guard.

        `threshold` must be the one the attempt was verified with (kept for the callers' API).
        """
        best = self.result.best
        return self.result.passed and best is not None and best.concept is not None


def attempt_concept(
    demos: Sequence[Demonstration],
    sketches: Sequence[Sketch],
    library: Library,
    config: LearnConfig,
    macros: MacroTable | None = None,
) -> Attempt:
    """Plan every demonstration over the library (without the concept itself), then generalize.

    `macros`: an optional footprint cache shared across calls (see `plan_demonstration`).
    """
    if config.snap:
        demos = [snap_to_lattice(d, config.plan.world) for d in demos]
    name = program_name(sketches[0].concept)
    others = {k: v for k, v in library.concepts().items() if k != name and name not in v.calls()}
    # The concept itself is kept out of `others`, so the planner's own instruction check could
    # never fire here: skip it rather than parse every instruction a second time.
    plan = dataclasses.replace(config.plan, check_instruction=False)
    plans = tuple(plan_demonstration(d, others, plan, macros) for d in demos)
    result = generalize(
        name,
        list(demos),
        [p.plans for p in plans],
        others,
        [s.to_task() for s in sketches],
        proposer=config.proposer or SymbolicProposer(),
        threshold=config.threshold,
        allow_outliers=config.allow_outliers,
        guard=config.guard,
    )
    return Attempt(name, plans, result)


def unseen_builds(attempt: Attempt) -> tuple[str, ...]:
    """What the chosen program builds at the sizes no demonstration showed (guard report lines)."""
    best, guard = attempt.result.best, attempt.result.guard
    if best is None or guard is None or best.concept is None:
        return ()
    return tuple(b.describe(best.concept.size_params) for b in guard.unseen)


def entry_of(attempt: Attempt, sources: Sequence[str], config: LearnConfig) -> LibraryEntry:
    """The library entry of a passed attempt, with its provenance."""
    best = attempt.result.best
    if best is None or best.concept is None:
        raise LearningError(f"could not learn {attempt.name!r}: no program was accepted")
    prov = Provenance(
        origin="learned",
        demos=tuple(str(s) for s in sources),
        plan=str(next((p for p in best.plans if p is not None), "")),
        score=round(best.score, 4),
        search=f"{config.plan.variant}, {config.plan.expansions} expansions",
        created=now_iso(),
        demo_scores=tuple(round(s, 4) for s in best.scores),
        outliers=tuple(str(sources[i]) for i in attempt.result.outliers),
        unseen=unseen_builds(attempt),
        proposer=config.proposer_name
        or ("symbolic" if config.proposer is None else type(config.proposer).__name__),
        sketcher=config.sketcher_name,
        llm_model=config.llm_model,
    )
    return LibraryEntry(best.concept, prov)


def _contradiction(source: str, best: VerifiedProgram, i: int) -> str:
    """One demonstration the best program does not reproduce, with how it differs."""
    if i >= len(best.details):
        return f"{source} (score {best.scores[i]:.3f})"
    d = best.details[i]
    what = f"score {d.score:.3f}, {d.placed} blocks placed for {d.expected} shown"
    if d.error:
        what += f", then: {d.error}"
    return f"{source} ({what})"


def refusal(attempt: Attempt, sources: Sequence[str], config: LearnConfig) -> str:
    """Why an attempt was refused, naming the demonstrations that contradict the best program."""
    result, best = attempt.result, attempt.result.best
    head = f"could not learn {attempt.name!r}: no program reaches the threshold {config.threshold}"
    if config.allow_outliers:
        head += f" on all but {config.allow_outliers} demonstration(s)"
    else:
        head += " on every demonstration"
    if best is None:
        return f"{head} ({result.reason}); the library was not changed"
    if not result.outliers and result.rejected_by_guard:
        return f"could not learn {attempt.name!r}: {result.reason}; the library was not changed"
    if result.outliers:
        named = "; ".join(_contradiction(sources[i], best, i) for i in result.outliers)
        why = f"the best program contradicts {named}"
        k = len(result.outliers)
        if k < len(sources) and config.allow_outliers < k:
            why += (
                f" (if {'that demonstration is' if k == 1 else 'those demonstrations are'} wrong, "
                f"--allow-outliers {k} lets {'it' if k == 1 else 'them'} disagree, named)"
            )
    else:
        why = result.reason
    return f"{head}: {why}; the library was not changed"


def learn_concept(
    demos: Sequence[Demonstration],
    library: Library,
    config: LearnConfig = LearnConfig(),
    sources: Sequence[str] = (),
) -> LearnOutcome:
    """Learn the concept the demonstrations' instructions name, reusing the library."""
    t0 = time.perf_counter()
    sources = list(sources) or [f"demo {i + 1}" for i in range(len(demos))]
    if not 0.0 <= config.threshold <= 1.0:
        raise LearningError(f"the verification threshold must lie in [0, 1], got {config.threshold}")
    if config.allow_outliers < 0:
        raise LearningError(f"--allow-outliers must be 0 or more, got {config.allow_outliers}")
    attempt = attempt_concept(demos, sketches_of(demos, sources, config.sketcher), library, config)
    best = attempt.result.best
    if not attempt.passed(config.threshold) or best is None:
        raise LearningError(refusal(attempt, sources, config))
    entry = entry_of(attempt, sources, config)
    return LearnOutcome(
        entry,
        best.score,
        attempt.plans,
        attempt.result.candidates_tried,
        time.perf_counter() - t0,
        entry.provenance.outliers,
        best.scores,
        entry.provenance.unseen,
    )


def find_demo_files(paths: Sequence[Path]) -> list[Path]:
    """demo.json files named directly or found below the given folders, sorted."""
    out: list[Path] = []
    for p in paths:
        if p.is_file():
            out.append(p)
        elif p.is_dir():
            found = sorted(p.rglob("demo.json"))
            if not found:
                raise LearningError(f"{p}: no demo.json below this folder")
            out.extend(found)
        else:
            raise LearningError(f"{p}: no such file or folder")
    return out
