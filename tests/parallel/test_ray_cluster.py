"""`spg eval --backend ray --ray-address` on a real three-node Ray cluster, also when a node dies.

The cluster (tests/parallel/ray_cluster.py) is a head and two worker nodes, each its own
`ray start` process with one CPU, on the loopback interface, with its own ports, temp dir and
token: it shares nothing with another Ray on the machine, and only its own processes are stopped
(also when the test fails). The evaluation is a small subset (two concepts of Dataset I, with
physics) whose JSON report must be identical, timings aside, to `--workers 1` — on the whole
cluster, and when one worker node is killed (SIGKILL to its process group) while it runs a task.
Ray starting is slow; the test prints how long the cluster took to start.

Under CI=true a missing Ray is a failure, not a skip.
"""

from __future__ import annotations

import importlib.util
import json
import os
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import pytest

from spg.eval.reference import paper_library
from spg.library.store import save_library

HAS_RAY = importlib.util.find_spec("ray") is not None
if not HAS_RAY and os.environ.get("CI") == "true":
    pytest.fail("ray (the test extra) is not installed: the Ray cluster test cannot run", pytrace=False)
pytestmark = pytest.mark.skipif(not HAS_RAY, reason="ray (the optional extra) is not installed")

ROOT = Path(__file__).resolve().parents[2]
SUBSET = ["--datasets", "I", "--concepts", "tower,row", "--per-size", "1", "--json"]
TASK = "ray::run_eval_job"  # the process title of a Ray worker running one evaluation job


def _spg() -> list[str]:
    exe = Path(sys.executable).with_name("spg")
    return [str(exe)] if exe.exists() else [sys.executable, "-m", "spg.cli.main"]


def _without_timings(value: Any) -> Any:
    """The report with every `seconds` field removed (the only thing allowed to differ)."""
    if isinstance(value, dict):
        return {k: _without_timings(v) for k, v in value.items() if k != "seconds"}
    if isinstance(value, list):
        return [_without_timings(v) for v in value]
    return value


def _report(out: subprocess.CompletedProcess[str]) -> Any:
    assert out.returncode == 0, out.stderr[-3000:]
    return _without_timings(json.loads(out.stdout))


@pytest.fixture(scope="module")
def cluster() -> Iterator[Any]:
    from tests.parallel.ray_cluster import LocalCluster

    pythonpath = os.pathsep.join(p for p in (str(ROOT), os.environ.get("PYTHONPATH", "")) if p)
    c = LocalCluster(workers=2, cpus=1, env={"PYTHONPATH": pythonpath})
    try:
        c.start()
        print(f"\nRay cluster of 3 nodes started in {c.started_in:.1f} s", file=sys.stderr)
        yield c
    finally:
        c.stop()


@pytest.fixture(scope="module")
def library(tmp_path_factory: pytest.TempPathFactory) -> Path:
    path = tmp_path_factory.mktemp("ray_cluster") / "lib.json"
    save_library(paper_library("I"), path)
    return path


@pytest.fixture(scope="module")
def serial(library: Path) -> Any:
    env = {**os.environ, "PYTHONPATH": str(ROOT)}
    cmd = [*_spg(), "eval", "--library", str(library), *SUBSET, "--workers", "1"]
    return _report(subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600, cwd=ROOT))


def _on_cluster(cluster: Any, library: Path) -> list[str]:
    return [
        *_spg(),
        "eval",
        "--library",
        str(library),
        *SUBSET,
        "--backend",
        "ray",
        "--ray-address",
        cluster.address,
        "--workers",
        "3",
    ]


def test_the_cluster_gives_the_results_of_one_worker(cluster: Any, library: Path, serial: Any) -> None:
    out = subprocess.run(
        _on_cluster(cluster, library),
        capture_output=True,
        text=True,
        env=cluster.environ(),
        timeout=600,
        cwd=ROOT,
    )
    assert _report(out) == serial
    assert serial["report"]["tasks"] and all(t["execution"] == "physics" for t in serial["report"]["tasks"])


def test_a_worker_node_lost_mid_run_costs_time_not_results(cluster: Any, library: Path, serial: Any) -> None:
    victim = cluster.nodes[1]
    proc = subprocess.Popen(
        _on_cluster(cluster, library),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        env=cluster.environ(),
        cwd=ROOT,
    )
    try:
        deadline = time.monotonic() + 600
        while not any(cmd.startswith(TASK) for _, cmd in victim.descendants()):
            assert proc.poll() is None, "the evaluation ended before the node ran a task"
            assert time.monotonic() < deadline, "no evaluation task ever ran on the worker node"
            time.sleep(0.05)
        killed = cluster.kill_node(victim)  # mid-task: the task it was running must run again elsewhere
        stdout, stderr = proc.communicate(timeout=600)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    assert len(killed) >= 3 and victim.proc.poll() is not None  # ray start, raylet, the task's worker ...
    assert _report(subprocess.CompletedProcess(proc.args, proc.returncode, stdout, stderr)) == serial
    assert cluster.alive_nodes() == 2
