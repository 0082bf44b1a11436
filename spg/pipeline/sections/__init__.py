"""The report's sections beyond the paper's tables, listed once, in report order (SECTIONS).

Each entry makes, for one run, a section maker `(run_dir, log) -> ExtraSection | None`; the
entries marked `alongside` read neither the neural modules nor the learned libraries (only the run
folder, or nothing of it), so `spg demo` makes them in a second process while the neural modules
pre-train (their makers are module-level functions, hence picklable).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

from spg.parallel import ParallelConfig
from spg.pipeline.jobs import Section
from spg.pipeline.sections.baseline_scaling import scaling_section
from spg.pipeline.sections.cost_curves import cost_curves_section
from spg.pipeline.sections.goal_planning import goal_planning_section
from spg.pipeline.sections.hand_demos import hand_demos_section
from spg.pipeline.sections.instruction_following import instruction_following_section
from spg.pipeline.sections.mcts_variants import mcts_variants_section
from spg.pipeline.sections.noise import noise_section
from spg.pipeline.sections.perception import perception_section
from spg.pipeline.sections.robot import robot_section


@dataclass(frozen=True)
class RunSettings:
    """What a section may need to know of the run: its seed, the neural modules' folder (None: the
    default) and whether they are used, and where parallel work runs."""

    seed: int
    neural_dir: Path | None
    neural: bool
    parallel: ParallelConfig


@dataclass(frozen=True)
class SectionEntry:
    """One report section: its name (for --no-<name> style switches), the maker of its maker for a
    run, and whether it can be made alongside pre-training."""

    name: str
    maker: Callable[[RunSettings], Section]
    alongside: bool = False


def _variants(run: RunSettings) -> Section:
    """The MCTS variants section of a run (its curve learns with the run's neural modules)."""
    from spg.eval.mcts_variants import VariantsConfig

    return mcts_variants_section(
        VariantsConfig(seed=run.seed), run.neural_dir, analytic=not run.neural, parallel=run.parallel
    )


SECTIONS: tuple[SectionEntry, ...] = (
    SectionEntry("instruction_following", lambda run: instruction_following_section),
    SectionEntry("mcts_variants", _variants),
    # not alongside: begun beside pre-training (now that the baselines load stored models, it would
    # begin there) it took 109 s against its 24 s alone, and the demo waited 83 s for it
    SectionEntry("perception", lambda run: perception_section),
    SectionEntry("hand_demos", lambda run: hand_demos_section, alongside=True),
    SectionEntry("goal_planning", lambda run: goal_planning_section),
    SectionEntry("noise", lambda run: noise_section, alongside=True),
    SectionEntry("robot", lambda run: robot_section, alongside=True),
    SectionEntry("cost_curves", lambda run: cost_curves_section),
    SectionEntry("baseline_scaling", lambda run: scaling_section, alongside=True),
)


def section_names() -> tuple[str, ...]:
    """The sections' names, in report order."""
    return tuple(s.name for s in SECTIONS)
