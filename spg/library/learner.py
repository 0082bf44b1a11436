"""Learn one concept: Sketch each demonstration, Plan over the library, Generalize to a program."""

from __future__ import annotations

import dataclasses
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, Sequence

from spg.core.errors import SpgError
from spg.demos.types import Demonstration
from spg.lang.program import program_name
from spg.library.store import Library, LibraryEntry, Provenance, now_iso
from spg.plan.api import PlanConfig, PlanResult, plan_demonstration
from spg.sketch.parser import parse_instruction
from spg.sketch.types import Sketch

if TYPE_CHECKING:
    from spg.generalize.proposer import Proposer


class LearningError(SpgError):
    """A concept could not be learned (inconsistent demos, low verification score ...)."""


@dataclass(frozen=True)
class LearnConfig:
    """How to learn one concept."""

    plan: PlanConfig = field(default_factory=PlanConfig)
    threshold: float = 0.9
    proposer: Proposer | None = (
        None  # None: the symbolic proposer (choices: spg.generalize.proposer.PROPOSERS)
    )


@dataclass(frozen=True)
class LearnOutcome:
    """A learned concept with its evidence."""

    entry: LibraryEntry
    score: float
    plans: tuple[PlanResult, ...]
    candidates_tried: int
    seconds: float


def sketches_of(demos: Sequence[Demonstration], sources: Sequence[str]) -> list[Sketch]:
    """Parse every demonstration's instruction; all must name the same concept."""
    from spg.sketch.types import SketchError

    sketches = []
    for demo, src in zip(demos, sources):
        try:
            sketches.append(parse_instruction(demo.instruction))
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
    result: Any

    @property
    def expansions(self) -> int:
        """MCTS expansions spent over all demonstrations."""
        return sum(p.expansions for p in self.plans)

    def passed(self, threshold: float) -> bool:
        """A verified program at or above the threshold exists."""
        best = self.result.best
        return best is not None and best.concept is not None and best.score >= threshold


def attempt_concept(
    demos: Sequence[Demonstration],
    sketches: Sequence[Sketch],
    library: Library,
    config: LearnConfig,
    macros: Any = None,
) -> Attempt:
    """Plan every demonstration over the library (without the concept itself), then generalize."""
    from spg.generalize import SymbolicProposer, generalize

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
    )
    return Attempt(name, plans, result)


def entry_of(attempt: Attempt, sources: Sequence[str], config: LearnConfig) -> LibraryEntry:
    """The library entry of a passed attempt, with its provenance."""
    best = attempt.result.best
    prov = Provenance(
        origin="learned",
        demos=tuple(str(s) for s in sources),
        plan=str(next((p for p in best.plans if p is not None), "")),
        score=round(best.score, 4),
        search=f"{config.plan.variant}, {config.plan.expansions} expansions",
        created=now_iso(),
    )
    return LibraryEntry(best.concept, prov)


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
    attempt = attempt_concept(demos, sketches_of(demos, sources), library, config)
    best = attempt.result.best
    if not attempt.passed(config.threshold):
        got = "no program" if best is None else f"best score {best.score:.3f}"
        why = f" ({attempt.result.reason})" if attempt.result.reason else ""
        raise LearningError(
            f"could not learn {attempt.name!r}: {got} is below the threshold {config.threshold}{why}; "
            "the library was not changed"
        )
    return LearnOutcome(
        entry_of(attempt, sources, config),
        best.score,
        attempt.plans,
        attempt.result.candidates_tried,
        time.perf_counter() - t0,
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
