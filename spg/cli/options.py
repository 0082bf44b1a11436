"""Option parsing shared by commands."""

from __future__ import annotations

from typing import TYPE_CHECKING

from spg.core.errors import SpgError

if TYPE_CHECKING:
    from spg.parallel import ParallelConfig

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
    neural_dir: object | None = None,
    seed: int = 0,
    k: int = 5,
):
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
