"""Option parsing shared by commands."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import spg.neural.planner_modules  # noqa: F401  (registers the "neural" head mover and policy)
from spg.cli.console import stderr_console
from spg.core.errors import SpgError
from spg.core.movers import HeadMover, PrimitivePolicy
from spg.library.learner import LearnConfig
from spg.plan.api import PlanConfig
from spg.plan.part_registry import HEAD_MOVERS, POLICIES, PartsContext
from spg.plan.variants import SEARCH_VARIANTS

if TYPE_CHECKING:
    from spg.parallel import ParallelConfig

LEARN_DEFAULTS = LearnConfig()  # the CLI's defaults are the library's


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
    """Validate a --search value against the registered search variants."""
    v = variant.lower()
    if v not in SEARCH_VARIANTS:
        raise UsageError(
            f"--search: unknown variant {variant!r} (choose {', '.join(SEARCH_VARIANTS.names())})"
        )
    return v


def search_help() -> str:
    """The --search help: the registered variants."""
    return "Search variant: " + " | ".join(SEARCH_VARIANTS.names())


def planner_parts_for(
    analytic: bool, neural_dir: Path | None
) -> tuple[HeadMover | None, PrimitivePolicy | None]:
    """The head mover and policy: with --analytic none (the planner's analytic defaults, sized to
    each demonstration's block edge), else the registered "neural" ones (pre-trained on demand)."""
    if analytic:
        return None, None
    err = stderr_console()
    ctx = PartsContext(neural_dir=neural_dir, log=lambda m: err.print(f"[yellow]{m}[/]"))
    return HEAD_MOVERS.get("neural")(ctx), POLICIES.get("neural")(ctx)


def plan_config(
    search: str,
    expansions: int,
    analytic: bool,
    neural_dir: Path | None = None,
    seed: int = 0,
    k: int = LEARN_DEFAULTS.plan.k,
) -> PlanConfig:
    """A PlanConfig: neural move_head and pi_neural (pre-trained on demand) unless --analytic."""
    if expansions < 1:
        raise UsageError("--expansions must be at least 1")
    if k < 1:
        raise UsageError("--k must be at least 1")
    variant = check_variant(search)
    mover, policy = planner_parts_for(analytic, neural_dir)
    return PlanConfig(variant=variant, expansions=expansions, seed=seed, k=k, head_mover=mover, policy=policy)


def parallel_config(workers: int | None, backend: str, ray_address: str | None) -> ParallelConfig:
    """--workers (default: the machine's cores), --backend, --ray-address as a ParallelConfig."""
    from spg.parallel import BACKENDS, ParallelConfig, default_workers

    if backend not in BACKENDS:
        raise UsageError(f"--backend: unknown back-end {backend!r} (choose {', '.join(BACKENDS.names())})")
    n = default_workers() if workers is None else workers
    if n < 1:
        raise UsageError(f"--workers must be at least 1 (got {n})")
    return ParallelConfig(workers=n, backend=backend, ray_address=ray_address)


WORKERS_HELP = "Processes (or Ray tasks) at once; default: the machine's cores. Results do not depend on it."
BACKEND_HELP = (
    "processes (this machine) or ray (a local Ray, or the cluster of --ray-address; pip install 'spg[ray]')."
)
RAY_ADDRESS_HELP = "Ray cluster address (default: $SPG_RAY_ADDRESS, else a local Ray)."
