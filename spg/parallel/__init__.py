"""Independent tasks on every core or on a Ray cluster, results in task order."""

from spg.parallel.runner import (
    BACKENDS,
    RAY_ADDRESS_ENV,
    Background,
    ParallelConfig,
    ProcessRunner,
    RayRunner,
    Runner,
    default_workers,
    in_background,
    make_runner,
    run_all,
    start_method,
    warm_up,
)

__all__ = [
    "BACKENDS",
    "RAY_ADDRESS_ENV",
    "Background",
    "ParallelConfig",
    "ProcessRunner",
    "RayRunner",
    "Runner",
    "default_workers",
    "in_background",
    "make_runner",
    "run_all",
    "start_method",
    "warm_up",
]
