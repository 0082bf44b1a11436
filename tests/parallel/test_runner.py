"""The runners: results in item order, identical whatever the workers or the back-end."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from spg.core.errors import BadInputError
from spg.eval.evaluate import evaluate
from spg.eval.reference import paper_library, replaced
from spg.eval.results import EvalConfig
from spg.parallel import BACKENDS, ParallelConfig, make_runner, run_all
from tests.parallel.draws import draw as _draw


def test_processes_keep_item_order_and_values():
    items = list(range(12))
    done: list[int] = []
    serial = run_all(_draw, items, ParallelConfig(workers=1))
    spread = run_all(_draw, items, ParallelConfig(workers=2), on_done=done.append)
    assert spread == serial == [_draw(i) for i in items]
    assert sorted(done) == items


def test_bad_backend_and_worker_count_are_user_errors():
    with pytest.raises(BadInputError, match=r"unknown parallel back-end 'threads' \(choose processes, ray\)"):
        make_runner(ParallelConfig(backend="threads"))
    with pytest.raises(BadInputError, match="--workers must be at least 1"):
        make_runner(ParallelConfig(workers=0))
    assert BACKENDS.names() == ("processes", "ray")


WRONG_STAIRCASE = """
def staircase(steps, objects):
    for i in range(steps):
        tower(i + 2, objects)
        move_head(dir='right')
"""


def _strip(report):
    return [dataclasses.replace(r, seconds=0.0) for r in report.tasks], report.accuracies


def test_evaluation_is_identical_on_one_and_two_workers():
    lib = replaced(paper_library("I"), "staircase", WRONG_STAIRCASE)
    cfg = EvalConfig(physics=True, fast_path=False, per_size=1, concepts=("tower", "staircase"))
    one = evaluate(lib, ("I",), cfg, progress=False, parallel=ParallelConfig(workers=1))
    two = evaluate(lib, ("I",), cfg, progress=False, parallel=ParallelConfig(workers=2))
    assert _strip(one) == _strip(two)
    wrong = [r for r in one.tasks if r.paper_concept == "staircase"]
    assert wrong and all(r.iou is not None and r.iou < 1.0 for r in wrong)  # a real, non-trivial score


def test_datasets_are_the_same_files_on_one_and_two_workers(tmp_path):
    from spg.demos.datasets import write_datasets

    kw = dict(which=("I",), concepts=("tower", "row", "staircase"), render=False, progress=False)
    a = write_datasets(tmp_path / "a", 3, parallel=ParallelConfig(workers=1), **kw)
    b = write_datasets(tmp_path / "b", 3, parallel=ParallelConfig(workers=2), **kw)
    rel_a = [p.relative_to(tmp_path / "a") for p in a["I"]]
    assert rel_a == [p.relative_to(tmp_path / "b") for p in b["I"]] and len(rel_a) == 9
    assert all(pa.read_text() == pb.read_text() for pa, pb in zip(a["I"], b["I"]))


def test_simulated_corpus_is_the_same_on_one_and_two_workers():
    from spg.neural.corpus import CorpusConfig
    from spg.neural.corpus_sim import generate_sim

    cfg = CorpusConfig(n_demos=24, seed=5, source="sim")
    one = generate_sim(cfg, ParallelConfig(workers=1), chunk=5)
    two = generate_sim(cfg, ParallelConfig(workers=2), chunk=5)
    # bitwise: the same function on the same inputs in this run, only split over processes
    for name in ("frame_positions", "frame_boxes", "placed_box", "step_supported"):
        assert np.array_equal(getattr(one, name), getattr(two, name), equal_nan=True), name
    # and the physics really ran: settled positions are not the lattice's to the last digit
    from spg.neural.corpus_gen import generate_lattice

    lattice = generate_lattice(CorpusConfig(n_demos=24, seed=5))
    assert not np.array_equal(one.frame_positions, lattice.frame_positions, equal_nan=True)


def test_workers_see_the_environment_of_the_moment_their_pool_starts(monkeypatch):
    from tests.parallel.draws import env_value

    two = ParallelConfig(workers=2)
    monkeypatch.setenv("SPG_TEST_RUNNER_VAR", "before")
    assert run_all(env_value, ["SPG_TEST_RUNNER_VAR"] * 2, two) == ["before"] * 2  # the fork server is up now
    monkeypatch.setenv("SPG_TEST_RUNNER_VAR", "after")
    assert run_all(env_value, ["SPG_TEST_RUNNER_VAR"] * 2, two) == ["after"] * 2


def test_one_call_in_the_background():
    from spg.parallel import in_background

    assert in_background(_draw, 11).result(timeout=120) == _draw(11)
    with pytest.raises(ValueError, match="negative"):  # the worker's exception comes back
        in_background(_draw, -1).result(timeout=120)


def test_a_background_call_can_be_stopped_before_it_ends(tmp_path):
    import os
    import time

    from spg.parallel import in_background
    from tests.parallel.draws import pid_then_sleep

    marker = tmp_path / "pid"
    call = in_background(pid_then_sleep, str(marker))
    deadline = time.monotonic() + 120
    while not marker.exists() and time.monotonic() < deadline:
        time.sleep(0.05)
    pid = int(marker.read_text())
    os.kill(pid, 0)  # the worker is running (sleeping for 10 minutes)
    call.stop()
    with pytest.raises(ProcessLookupError):  # ended and reaped, not left running
        os.kill(pid, 0)
    call.stop()  # twice is harmless
