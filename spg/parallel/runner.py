"""Run independent tasks on every core, or on a Ray cluster, with results in task order.

A task is `fn(item)` for a picklable top-level `fn` and a picklable item; whatever carries
randomness must be derived from the item (its seed), never from the worker, so the results are
identical whatever the number of workers or the backend (docs/design.md, "Scale").

Back-ends (name-keyed, `BACKENDS`): `processes` (the standard library's process pool; one
process does the work in order when workers = 1) and `ray` (a local Ray when no address is
given, a cluster otherwise; `pip install 'spg[ray]'`).
"""

from __future__ import annotations

import importlib
import multiprocessing
import os
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from dataclasses import dataclass
from multiprocessing import forkserver
from typing import Any, Generic, Protocol, TypeVar

from spg.core.errors import BadInputError
from spg.core.registry import Registry

T = TypeVar("T")
R = TypeVar("R")
Done = Callable[[int], None]

RAY_ADDRESS_ENV = "SPG_RAY_ADDRESS"


def default_workers() -> int:
    """The machine's cores (the CPUs this process may run on)."""
    try:
        return max(1, len(os.sched_getaffinity(0)))
    except AttributeError:  # not on Linux
        return max(1, os.cpu_count() or 1)


@dataclass(frozen=True)
class ParallelConfig:
    """Where tasks run.

    workers: processes (or Ray tasks in flight) at once; 1 runs in this process, in order.
    backend: a name in BACKENDS.
    ray_address: a Ray cluster ('ray://host:10001' or 'auto'); None starts a local Ray
        (or reads $SPG_RAY_ADDRESS).
    """

    workers: int = 1
    backend: str = "processes"
    ray_address: str | None = None


class Runner(Protocol):
    """Maps a function over items; results in item order."""

    def map(self, fn: Callable[[T], R], items: Sequence[T], on_done: Done | None = None) -> list[R]:
        """fn(item) for every item; on_done(index) as each finishes (for progress bars)."""
        ...


def _adopt_environment(environ: dict[str, str]) -> None:
    """A worker's initializer: the parent's environment at the time the pool started.

    A forkserver child inherits the fork server's environment, which is the parent's when the
    server started; a variable set since (e.g. $SPG_NEURAL_DIR) must still reach the task.
    (The working directory and sys.path come with every new process already.)
    """
    if dict(os.environ) != environ:
        os.environ.clear()
        os.environ.update(environ)


def start_method() -> str:
    """'forkserver' where the platform has it, else 'spawn' (never a plain fork; see ProcessRunner)."""
    return "forkserver" if "forkserver" in multiprocessing.get_all_start_methods() else "spawn"


def warm_up(modules: Sequence[str]) -> None:
    """Start the fork server now, importing `modules` once in it, in the background.

    Every later pool's worker is a fork of that server, so it starts with the modules imported
    (torch, PyBullet, spg ...) instead of importing them itself. The preload list counts only
    for the first start of the server in this process; later calls change nothing.
    """
    if start_method() != "forkserver":
        return
    multiprocessing.get_context("forkserver").set_forkserver_preload(list(modules))
    forkserver.ensure_running()


class Background(Generic[R]):
    """One call running in a worker process (see `in_background`)."""

    def __init__(self, fn: Callable[[T], R], item: T) -> None:
        warm_up([fn.__module__])
        ctx = multiprocessing.get_context(start_method())
        self._pool = ctx.Pool(1, initializer=_adopt_environment, initargs=(dict(os.environ),))
        self._result = self._pool.apply_async(fn, (item,))

    def result(self, timeout: float | None = None) -> R:
        """Wait for the call's result (its exception is raised here); then the worker is closed."""
        try:
            return self._result.get(timeout)
        finally:
            self.stop()

    def stop(self) -> None:
        """End the worker now, finished or not (nothing is left running; safe to call twice)."""
        self._pool.terminate()
        self._pool.join()


def in_background(fn: Callable[[T], R], item: T) -> Background[R]:
    """fn(item) in one worker process (forked from the fork server) while this process goes on.

    For overlapping two stages of which one leaves a core idle. `.result()` waits for it;
    `.stop()` ends it early (e.g. when the stage beside it failed).
    """
    return Background(fn, item)


class ProcessRunner:
    """The standard library's process pool; in-process when workers = 1.

    Workers are forked from a fork server (spawned where there is none), never from this
    process: a fork of a process whose PyTorch or PyBullet already holds threads or a client can
    hang. The fork server is a fresh process that imports once the first pool's task module (or
    what `warm_up` named before); it holds no threads or clients, and it lives on, so every
    pool's workers start in milliseconds instead of each re-importing torch and PyBullet (about
    2-3 s a worker). Each worker takes this process's environment.
    """

    def __init__(self, workers: int) -> None:
        self.workers = max(1, workers)

    def map(self, fn: Callable[[T], R], items: Sequence[T], on_done: Done | None = None) -> list[R]:
        """fn over items, at most `workers` at a time."""
        if self.workers == 1 or len(items) <= 1:
            out = []
            for i, item in enumerate(items):
                out.append(fn(item))
                if on_done is not None:
                    on_done(i)
            return out
        results: list[R | None] = [None] * len(items)
        warm_up([fn.__module__])
        ctx = multiprocessing.get_context(start_method())
        with ProcessPoolExecutor(
            max_workers=min(self.workers, len(items)),
            mp_context=ctx,
            initializer=_adopt_environment,
            initargs=(dict(os.environ),),
        ) as pool:
            futures = {pool.submit(fn, item): i for i, item in enumerate(items)}
            for fut in as_completed(futures):
                i = futures[fut]
                results[i] = fut.result()
                if on_done is not None:
                    on_done(i)
        return results  # type: ignore[return-value]  # every slot is filled above


def _ray_messages_to_stderr() -> None:
    """Send what Ray's driver prints about tasks (a retry, a lost node) to stderr, never stdout.

    Ray prints those messages on stdout, where a command's own output goes (`spg eval --json`).
    They are re-routed in Ray's printing function; a Ray without it is left as it is.
    """
    try:
        worker: Any = importlib.import_module("ray._private.worker")
    except ImportError:
        return
    original = getattr(worker, "print_to_stdstream", None)
    if original is None or getattr(original, "spg_to_stderr", False):
        return

    def to_stderr(data: dict[str, Any], *args: Any, **kwargs: Any) -> Any:
        return original({**data, "is_err": True}, *args, **kwargs)

    to_stderr.spg_to_stderr = True  # type: ignore[attr-defined]  # marks the wrapper (set once)
    worker.print_to_stdstream = to_stderr


RAY_RETRIES = 5  # retries of a task whose worker or node died (never of the task's own exception)


class RayRunner:
    """Ray tasks, `workers` in flight at once, on a local Ray or a cluster.

    A node lost mid-run costs time, not results: a task that was running there is run again
    elsewhere (Ray's `max_retries`, for system failures only — a task's own exception is
    raised, never retried), and its result is the same because every task's randomness comes
    from its item. Small results travel inline to this driver, so no finished result lives only
    on a node that can be lost (larger ones are rebuilt from their task if their node is lost).
    """

    def __init__(self, workers: int, address: str | None) -> None:
        try:
            # Typed as Any on purpose: Ray is an optional extra, absent from most environments.
            ray: Any = importlib.import_module("ray")
        except ImportError:
            raise BadInputError(
                "--backend ray needs Ray, which is an optional extra: pip install 'spg[ray]' "
                "(or pip install ray)"
            ) from None
        self._ray = ray
        _ray_messages_to_stderr()
        self.workers = max(1, workers)
        self.address = address or os.environ.get(RAY_ADDRESS_ENV) or None
        if not ray.is_initialized():
            if self.address:
                ray.init(address=self.address, include_dashboard=False, log_to_driver=False)
            else:
                ray.init(num_cpus=self.workers, include_dashboard=False, log_to_driver=False)

    def map(self, fn: Callable[[T], R], items: Sequence[T], on_done: Done | None = None) -> list[R]:
        """fn over items as Ray tasks; at most `workers` in flight."""
        ray = self._ray
        remote = ray.remote(num_cpus=1, max_retries=RAY_RETRIES, retry_exceptions=False)(fn)
        results: list[R | None] = [None] * len(items)
        pending: dict[object, int] = {}
        todo = list(enumerate(items))
        while todo or pending:
            while todo and len(pending) < self.workers:
                i, item = todo.pop(0)
                pending[remote.remote(item)] = i
            ready, _ = ray.wait(list(pending), num_returns=1)
            for ref in ready:
                i = pending.pop(ref)
                results[i] = ray.get(ref)
                if on_done is not None:
                    on_done(i)
        return results  # type: ignore[return-value]  # every slot is filled above


BACKENDS: Registry[Callable[[ParallelConfig], Runner]] = Registry("parallel back-end")
BACKENDS.register("processes", lambda c: ProcessRunner(c.workers))
BACKENDS.register("ray", lambda c: RayRunner(c.workers, c.ray_address))


def make_runner(config: ParallelConfig) -> Runner:
    """The runner of a configuration (BadInputError for an unknown back-end or a bad count)."""
    if config.workers < 1:
        raise BadInputError(f"--workers must be at least 1 (got {config.workers})")
    return BACKENDS.get(config.backend)(config)


def run_all(
    fn: Callable[[T], R], items: Iterable[T], config: ParallelConfig, on_done: Done | None = None
) -> list[R]:
    """fn over items with the configured runner; results in item order."""
    return make_runner(config).map(fn, list(items), on_done)
