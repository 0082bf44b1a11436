"""Independent tasks on every core or on a Ray cluster, results in task order."""

from spg.parallel.runner import (
    BACKENDS,
    RAY_ADDRESS_ENV,
    ParallelConfig,
    ProcessRunner,
    RayRunner,
    Runner,
    default_workers,
    make_runner,
    run_all,
)

__all__ = [
    "BACKENDS",
    "RAY_ADDRESS_ENV",
    "ParallelConfig",
    "ProcessRunner",
    "RayRunner",
    "Runner",
    "default_workers",
    "make_runner",
    "run_all",
]
