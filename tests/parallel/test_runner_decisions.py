"""The runner's decisions, one by one: how many workers, where a task runs, result and progress order,
the environment a worker takes, and the Ray loop's scheduling (on a stand-in `ray` module).

tests/parallel/test_runner.py checks whole evaluations on one and two workers, and
tests/parallel/test_ray_cluster.py a real Ray cluster; the Ray runner's loop is pinned here on a
recording stand-in, which finishes tasks in an order the test chooses (a real Ray's order is
the machine's).
"""

from __future__ import annotations

import os
import sys
import types
from typing import Any

import pytest

import spg.parallel.runner as runner
from spg.core.errors import BadInputError
from spg.parallel import ParallelConfig, make_runner, run_all
from spg.parallel.runner import RAY_RETRIES, ProcessRunner, RayRunner, default_workers
from tests.parallel.draws import draw, sleep_then_pid


def test_default_workers_are_the_cores_this_process_may_use(monkeypatch):
    assert default_workers() == len(os.sched_getaffinity(0))
    monkeypatch.setattr(os, "sched_getaffinity", lambda _pid: {0, 3, 5})
    assert default_workers() == 3
    monkeypatch.setattr(os, "sched_getaffinity", lambda _pid: set())
    assert default_workers() == 1
    monkeypatch.delattr(os, "sched_getaffinity")
    monkeypatch.setattr(os, "cpu_count", lambda: 6)
    assert default_workers() == 6
    monkeypatch.setattr(os, "cpu_count", lambda: None)
    assert default_workers() == 1


def test_start_method_is_the_fork_server_where_there_is_one(monkeypatch):
    import multiprocessing

    assert runner.start_method() == "forkserver"  # Linux
    monkeypatch.setattr(multiprocessing, "get_all_start_methods", lambda: ["spawn", "fork"])
    assert runner.start_method() == "spawn"
    started = []
    monkeypatch.setattr(runner.forkserver, "ensure_running", lambda: started.append(1))
    runner.warm_up(["json"])  # no fork server on this platform: nothing started
    assert started == []


def test_warm_up_preloads_the_modules_and_starts_the_server(monkeypatch):
    import multiprocessing

    calls: list[Any] = []
    ctx = multiprocessing.get_context("forkserver")
    monkeypatch.setattr(type(ctx), "set_forkserver_preload", lambda self, mods: calls.append(mods))
    monkeypatch.setattr(runner.forkserver, "ensure_running", lambda: calls.append("running"))
    runner.warm_up(("json", "math"))
    assert calls == [["json", "math"], "running"]


def test_a_worker_adopts_the_environment_it_was_given():
    saved = dict(os.environ)
    try:
        wanted = {**saved, "SPG_TEST_ADOPTED": "yes"}
        wanted.pop("HOME", None)
        runner._adopt_environment(wanted)
        assert dict(os.environ) == wanted
        runner._adopt_environment(dict(os.environ))  # already equal: unchanged
        assert dict(os.environ) == wanted
    finally:
        os.environ.clear()
        os.environ.update(saved)


def test_one_worker_runs_in_this_process_in_order():
    done: list[int] = []
    out = ProcessRunner(1).map(sleep_then_pid, [0.02, 0.0, 0.01], done.append)
    assert [s for s, _ in out] == [0.02, 0.0, 0.01] and done == [0, 1, 2]
    assert {pid for _, pid in out} == {os.getpid()}
    assert ProcessRunner(0).workers == 1 and ProcessRunner(-3).workers == 1
    # one item: no pool either, whatever the workers
    ((_, pid),) = ProcessRunner(4).map(sleep_then_pid, [0.0])
    assert pid == os.getpid()
    assert ProcessRunner(4).map(sleep_then_pid, []) == []


def test_workers_return_results_in_item_order_and_progress_as_they_finish():
    done: list[int] = []
    items = [1.0, 0.0, 0.0, 0.0]
    out = ProcessRunner(2).map(sleep_then_pid, items, done.append)
    assert [s for s, _ in out] == items
    pids = {pid for _, pid in out}
    assert os.getpid() not in pids and len(pids) == 2  # two worker processes, never this one
    assert sorted(done) == [0, 1, 2, 3] and done[-1] == 0  # the slow first item finishes last
    assert ProcessRunner(3).map(draw, [1, 2, 3, 4, 5]) == [draw(i) for i in [1, 2, 3, 4, 5]]


def test_make_runner_and_run_all():
    one = make_runner(ParallelConfig(workers=1))
    assert isinstance(one, ProcessRunner) and one.workers == 1
    three = make_runner(ParallelConfig(workers=3))
    assert isinstance(three, ProcessRunner) and three.workers == 3
    with pytest.raises(BadInputError, match=r"^--workers must be at least 1 \(got -2\)$"):
        make_runner(ParallelConfig(workers=-2))
    assert run_all(draw, (i for i in range(3)), ParallelConfig()) == [draw(0), draw(1), draw(2)]
    seen: list[int] = []
    run_all(draw, iter([5, 6]), ParallelConfig(), on_done=seen.append)
    assert seen == [0, 1]


# ----- the Ray loop, on a stand-in `ray` that records what it is asked -----


class FakeRay(types.ModuleType):
    """Runs each task when submitted and returns ready refs in the order `finish` says."""

    def __init__(self, initialized: bool = False) -> None:
        super().__init__("ray")
        self.initialized = initialized
        self.inits: list[dict[str, Any]] = []
        self.options: dict[str, Any] = {}
        self.in_flight: list[int] = []
        self.max_in_flight = 0
        self.waits: list[tuple[int, int]] = []
        self.finish_last: set[Any] = set()

    def is_initialized(self) -> bool:
        return self.initialized

    def init(self, **kwargs: Any) -> None:
        self.inits.append(kwargs)
        self.initialized = True

    def remote(self, **options: Any):
        self.options = options

        def wrap(fn):
            ray = self

            class Remote:
                @staticmethod
                def remote(item):
                    ref = ("ref", item)
                    ray._results = {**getattr(ray, "_results", {}), ref: fn(item)}
                    ray.in_flight.append(item)
                    ray.max_in_flight = max(ray.max_in_flight, len(ray.in_flight))
                    return ref

            return Remote

        return wrap

    def wait(self, refs: list[Any], num_returns: int = 1):
        self.waits.append((len(refs), num_returns))
        early = [r for r in refs if r[1] not in self.finish_last] or refs
        ready = early[:num_returns]
        for r in ready:
            self.in_flight.remove(r[1])
        return ready, [r for r in refs if r not in ready]

    def get(self, ref: Any) -> Any:
        return self._results[ref]


@pytest.fixture
def fake_ray(monkeypatch):
    ray = FakeRay()
    monkeypatch.setitem(sys.modules, "ray", ray)
    monkeypatch.delenv(runner.RAY_ADDRESS_ENV, raising=False)
    monkeypatch.setattr(runner, "_ray_messages_to_stderr", lambda: None)
    return ray


def test_ray_keeps_workers_in_flight_and_results_in_item_order(fake_ray):
    fake_ray.finish_last = {10}
    done: list[int] = []
    out = RayRunner(2, None).map(draw, [10, 11, 12, 13, 14], done.append)
    assert out == [draw(i) for i in [10, 11, 12, 13, 14]]
    assert fake_ray.max_in_flight == 2
    assert sorted(done) == [0, 1, 2, 3, 4] and done[-1] == 0  # item 0 finished last, still first in the list
    assert all(n == 1 for _, n in fake_ray.waits) and fake_ray.waits[0][0] == 2
    assert fake_ray.options == {"num_cpus": 1, "max_retries": RAY_RETRIES, "retry_exceptions": False}
    assert RAY_RETRIES == 5
    assert fake_ray.inits == [{"num_cpus": 2, "include_dashboard": False, "log_to_driver": False}]


def test_ray_one_worker_runs_one_task_at_a_time(fake_ray):
    assert RayRunner(0, None).map(draw, [1, 2, 3]) == [draw(1), draw(2), draw(3)]
    assert fake_ray.max_in_flight == 1
    assert fake_ray.inits[0]["num_cpus"] == 1
    assert RayRunner(3, None).map(draw, []) == []


def test_ray_connects_to_the_address_given_or_in_the_environment(fake_ray, monkeypatch):
    assert RayRunner(2, "ray://head:10001").address == "ray://head:10001"
    assert fake_ray.inits == [
        {"address": "ray://head:10001", "include_dashboard": False, "log_to_driver": False}
    ]
    fake_ray.initialized = False
    monkeypatch.setenv(runner.RAY_ADDRESS_ENV, "auto")
    assert RayRunner(2, None).address == "auto"
    assert fake_ray.inits[-1]["address"] == "auto"
    monkeypatch.setenv(runner.RAY_ADDRESS_ENV, "")
    fake_ray.initialized = False
    assert RayRunner(2, None).address is None
    assert "address" not in fake_ray.inits[-1]
    # an already initialised Ray is used as it is
    count = len(fake_ray.inits)
    RayRunner(2, "ray://other:1")
    assert len(fake_ray.inits) == count


def test_ray_missing_is_a_user_error_naming_the_extra(monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # import ray raises ImportError
    message = r"^--backend ray needs Ray, which is an optional extra: pip install 'spg\[ray\]' \(or pip install ray\)$"
    with pytest.raises(BadInputError, match=message):
        RayRunner(1, None)


def test_ray_task_messages_go_to_stderr(monkeypatch):
    printed: list[tuple[dict[str, Any], tuple[Any, ...]]] = []
    worker = types.ModuleType("ray._private.worker")
    worker.print_to_stdstream = lambda data, *args, **kw: printed.append((data, args))  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "ray._private.worker", worker)
    runner._ray_messages_to_stderr()
    wrapped = worker.print_to_stdstream  # type: ignore[attr-defined]
    runner._ray_messages_to_stderr()  # once only: not wrapped twice
    assert worker.print_to_stdstream is wrapped  # type: ignore[attr-defined]
    worker.print_to_stdstream({"lines": ["retrying"], "is_err": False}, 7)  # type: ignore[attr-defined]
    assert printed == [({"lines": ["retrying"], "is_err": True}, (7,))]
    seen_kw: list[dict[str, Any]] = []
    keyed = types.ModuleType("ray._private.worker")
    keyed.print_to_stdstream = lambda data, *args, **kw: seen_kw.append(kw)  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "ray._private.worker", keyed)
    runner._ray_messages_to_stderr()
    keyed.print_to_stdstream({"lines": []}, file="x")  # type: ignore[attr-defined]
    assert seen_kw == [{"file": "x"}]
    assert worker.print_to_stdstream.spg_to_stderr is True  # type: ignore[attr-defined]
    # a Ray without the printing function, or without that module: left alone, no error
    bare = types.ModuleType("ray._private.worker")
    monkeypatch.setitem(sys.modules, "ray._private.worker", bare)
    runner._ray_messages_to_stderr()
    assert not hasattr(bare, "print_to_stdstream")
    monkeypatch.setitem(sys.modules, "ray._private.worker", None)
    runner._ray_messages_to_stderr()


def test_background_and_pool_workers_come_from_the_fork_server():
    from spg.parallel import in_background
    from tests.parallel.draws import parent_pid

    assert in_background(parent_pid, None).result(timeout=120) != os.getpid()  # not forked from here
    assert os.getpid() not in ProcessRunner(2).map(parent_pid, [1, 2])
    assert os.getpid() not in {
        pid for _, pid in ProcessRunner(2).map(sleep_then_pid, [0.0, 0.0])
    }  # two: a pool


def test_at_most_workers_processes_whatever_the_cores(monkeypatch):
    monkeypatch.setattr(os, "cpu_count", lambda: 8)  # a pool's default size would be 8
    out = ProcessRunner(2).map(sleep_then_pid, [0.5, 0.5, 0.5, 0.5])
    assert len({pid for _, pid in out}) == 2


def test_a_background_call_takes_the_environment_of_its_start(monkeypatch):
    from spg.parallel import in_background
    from tests.parallel.draws import env_value

    monkeypatch.setenv("SPG_TEST_BACKGROUND_VAR", "before")
    assert in_background(env_value, "SPG_TEST_BACKGROUND_VAR").result(timeout=120) == "before"
    monkeypatch.setenv("SPG_TEST_BACKGROUND_VAR", "after")  # the fork server started with "before"
    assert in_background(env_value, "SPG_TEST_BACKGROUND_VAR").result(timeout=120) == "after"


def test_waiting_for_a_background_result_times_out():
    import multiprocessing
    import time

    from spg.parallel import in_background

    call = in_background(sleep_then_pid, 30.0)
    start = time.monotonic()
    with pytest.raises(multiprocessing.TimeoutError):
        call.result(timeout=0.5)
    assert time.monotonic() - start < 20
