"""Option parsing shared by commands."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from spg.core.errors import SpgError

if TYPE_CHECKING:
    from spg.plan.api import PlanConfig

SEARCH_VARIANTS = ("mcts+l+p", "mcts+l-p", "mcts-l+p")


class UsageError(SpgError):
    """A command-line value is malformed."""


def parse_sizes(text: str) -> list[int]:
    """'3,4,5' or '6-10' -> sizes."""
    out: list[int] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part:
                a, b = part.split("-", 1)
                out.extend(range(int(a), int(b) + 1))
            elif part:
                out.append(int(part))
        except ValueError:
            raise UsageError(f"--sizes: cannot read {part!r} (expected e.g. 3,4,5 or 6-10)") from None
    if not out or min(out) < 1:
        raise UsageError("--sizes: give positive sizes, e.g. 3,4,5")
    return out


def check_variant(variant: str) -> str:
    """Validate a --search value."""
    v = variant.lower()
    if v not in SEARCH_VARIANTS:
        raise UsageError(f"--search: unknown variant {variant!r} (choose {', '.join(SEARCH_VARIANTS)})")
    return v


def plan_config(
    search: str,
    expansions: int,
    analytic: bool,
    neural_dir: Path | None = None,
    seed: int = 0,
    k: int = 5,
) -> PlanConfig:
    """A PlanConfig: neural move_head and pi_neural (pre-trained on demand) unless --analytic."""
    from spg.plan.api import PlanConfig

    if expansions < 1:
        raise UsageError("--expansions must be at least 1")
    if k < 1:
        raise UsageError("--k must be at least 1")
    variant = check_variant(search)
    if analytic:
        return PlanConfig(variant=variant, expansions=expansions, seed=seed, k=k)
    from spg.cli.console import stderr_console
    from spg.neural.provide import ensure_modules, planner_parts

    err = stderr_console()
    mover, policy = planner_parts(ensure_modules(neural_dir, log=lambda m: err.print(f"[yellow]{m}[/]")))
    return PlanConfig(variant=variant, expansions=expansions, seed=seed, k=k, head_mover=mover, policy=policy)
