"""Learn one concept: Sketch each demonstration, Plan over the library, Generalize to a program."""
from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Sequence

from spg.core.errors import SpgError
from spg.demos.types import Demonstration
from spg.lang.program import program_name
from spg.library.store import Library, LibraryEntry, Provenance, now_iso
from spg.plan.api import PlanConfig, PlanResult, plan_demonstration
from spg.sketch.parser import Sketch, parse_instruction


class LearningError(SpgError):
    """A concept could not be learned (inconsistent demos, low verification score ...)."""


@dataclass(frozen=True)
class LearnConfig:
    """How to learn one concept."""

    plan: PlanConfig = field(default_factory=PlanConfig)
    threshold: float = 0.9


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
    sketches = [parse_instruction(d.instruction) for d in demos]
    names = {s.concept for s in sketches}
    if len(names) != 1:
        pairs = ", ".join(f"{src}: {s.concept}" for src, s in zip(sources, sketches))
        raise LearningError(f"the demonstrations name different concepts ({pairs})")
    return sketches


def learn_concept(
    demos: Sequence[Demonstration], library: Library, config: LearnConfig = LearnConfig(),
    sources: Sequence[str] = (),
) -> LearnOutcome:
    """Learn the concept the demonstrations' instructions name, reusing the library."""
    from spg.generalize import generalize

    t0 = time.perf_counter()
    sources = list(sources) or [f"demo {i + 1}" for i in range(len(demos))]
    sketches = sketches_of(demos, sources)
    name = program_name(sketches[0].concept)
    others = {k: v for k, v in library.concepts().items() if k != name and name not in v.calls()}
    plans = tuple(plan_demonstration(d, others, config.plan) for d in demos)
    result = generalize(name, list(demos), [p.plans for p in plans], others,
                        [s.to_task() for s in sketches], threshold=config.threshold)
    best = result.best
    if best is None or best.concept is None or best.score < config.threshold:
        got = "no program" if best is None else f"best score {best.score:.3f}"
        why = f" ({result.reason})" if getattr(result, "reason", "") else ""
        raise LearningError(
            f"could not learn {name!r}: {got} is below the threshold {config.threshold}{why}; "
            "the library was not changed"
        )
    prov = Provenance(
        origin="learned", demos=tuple(str(s) for s in sources), plan=str(next((p for p in best.plans if p is not None), "")),
        score=round(best.score, 4), search=f"{config.plan.variant}, {config.plan.expansions} expansions",
        created=now_iso(),
    )
    return LearnOutcome(LibraryEntry(best.concept, prov), best.score, plans, result.candidates_tried,
                        time.perf_counter() - t0)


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
