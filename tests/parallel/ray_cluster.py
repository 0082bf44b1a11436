"""A real Ray cluster on this machine: a head and worker nodes as separate `ray start` processes.

Each node is `ray start --block` in its own session, bound to the loopback address, with its own
ports (all chosen free), and the cluster has its own temp dir and token, so it shares nothing
with any other Ray on the machine. `kill_node` ends one node (its `ray start`, raylet and
workers) by the process ids of its process tree; `stop` ends every process this cluster started
— the nodes' process trees, then any process left whose command line names the cluster's temp
dir — and never calls `ray stop` (which would end every Ray of the user's).
"""

from __future__ import annotations

import os
import secrets
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path

# Every node binds to the loopback address only. Ray replaces a loopback address by the machine's
# routable one unless it is told it runs no multi-node cluster (RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER=0,
# which on Linux changes only that): the head and the driver run so; a worker node, which Ray's CLI
# refuses to start so, runs Ray's CLI with that replacement turned off (tests/parallel/ray_node.py).
HOST = "127.0.0.1"
LOOPBACK_ONLY = {"RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER": "0"}

# Quick failure detection: a killed node is declared dead within about two seconds.
FAST_HEALTH = {
    "RAY_health_check_initial_delay_ms": "0",
    "RAY_health_check_period_ms": "500",
    "RAY_health_check_timeout_ms": "1000",
    "RAY_health_check_failure_threshold": "3",
    "RAY_USAGE_STATS_ENABLED": "0",
    # a loaded machine (2 cores shared) can take more than Ray's 30 s to register a node
    "RAY_raylet_start_wait_time_s": "300",
}


def free_ports(n: int) -> list[int]:
    """n distinct TCP ports free on HOST right now."""
    socks, ports = [], []
    try:
        for _ in range(n):
            s = socket.socket()
            s.bind((HOST, 0))
            socks.append(s)
            ports.append(s.getsockname()[1])
    finally:
        for s in socks:
            s.close()
    return ports


def ray_exe() -> str:
    """The `ray` command of this Python environment."""
    exe = Path(sys.executable).with_name("ray")
    return str(exe) if exe.exists() else "ray"


@dataclass
class Node:
    """One `ray start --block` process (the leader of its own process group)."""

    name: str
    proc: subprocess.Popen[bytes]
    log: Path

    @property
    def pid(self) -> int:
        """The process id of the node's `ray start` (also its process group id)."""
        return self.proc.pid

    def descendants(self) -> list[tuple[int, str]]:
        """(pid, command line) of the node's processes: its `ray start` and everything below it.

        Ray starts its worker processes in process groups of their own, so the node is its
        process tree (by parent id), not its process group.
        """
        return [(pid, cmd) for pid, (_, cmd, _) in _tree(self.pid).items()]


def _processes() -> dict[int, tuple[int, str, str]]:
    """pid -> (parent pid, command line, start time) of every process now."""
    out = {}
    for entry in Path("/proc").iterdir():
        if not entry.name.isdigit():
            continue
        try:
            stat = (entry / "stat").read_text()
            cmd = (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace").strip()
        except (FileNotFoundError, ProcessLookupError, PermissionError, OSError):
            continue
        fields = stat[stat.rindex(")") + 2 :].split()
        out[int(entry.name)] = (int(fields[1]), cmd, fields[19])
    return out


def _tree(root: int) -> dict[int, tuple[int, str, str]]:
    """The processes of the tree below (and including) root."""
    procs = _processes()
    keep = {root} if root in procs else set()
    grew = True
    while grew:
        grew = False
        for pid, (ppid, _, _) in procs.items():
            if ppid in keep and pid not in keep:
                keep.add(pid)
                grew = True
    return {pid: procs[pid] for pid in keep}


def alive(procs: dict[int, tuple[int, str, str]]) -> list[int]:
    """The processes still running as the same process (a zombie is not running)."""
    now = _processes()
    return [
        pid
        for pid, (_, _, started) in procs.items()
        if pid in now and now[pid][2] == started and _state(pid) not in ("Z", "X")
    ]


def _state(pid: int) -> str:
    try:
        stat = Path(f"/proc/{pid}/stat").read_text()
    except (FileNotFoundError, ProcessLookupError, OSError):
        return "X"
    return stat[stat.rindex(")") + 2 :].split()[0]


def _kill(procs: dict[int, tuple[int, str, str]], sig: signal.Signals) -> None:
    """Send sig to each process still alive as the same process (same start time: no reused pid)."""
    now = _processes()
    for pid, (_, _, started) in procs.items():
        if pid in now and now[pid][2] == started:
            try:
                os.kill(pid, sig)
            except ProcessLookupError:
                pass


@dataclass
class LocalCluster:
    """A head and `workers` worker nodes, `cpus` CPUs each, on HOST (loopback)."""

    workers: int = 2
    cpus: int = 1
    env: dict[str, str] = field(default_factory=dict)
    temp_dir: Path = field(default_factory=lambda: Path(tempfile.mkdtemp(prefix="spgray", dir="/tmp")))
    nodes: list[Node] = field(default_factory=list)
    port: int = 0
    started_in: float = 0.0

    @property
    def address(self) -> str:
        """The head's GCS address, what `--ray-address` takes."""
        return f"{HOST}:{self.port}"

    token: str = field(default_factory=lambda: secrets.token_hex(32))

    def environ(self) -> dict[str, str]:
        """The environment of a driver that joins the cluster (its token, the loopback address)."""
        return {**self._node_env(), **LOOPBACK_ONLY}

    def _node_env(self) -> dict[str, str]:
        """The environment of the cluster's nodes."""
        return {
            **os.environ,
            **FAST_HEALTH,
            "RAY_AUTH_MODE": "token",
            "RAY_AUTH_TOKEN": self.token,
            **self.env,
        }

    def _start(self, name: str, args: list[str], head: bool) -> Node:
        ports = free_ports(8)
        worker_ports = ",".join(str(p) for p in free_ports(4))
        ray = [ray_exe()] if head else [sys.executable, "-m", "tests.parallel.ray_node"]
        cmd = [
            *ray,
            "start",
            *args,
            "--block",
            f"--node-ip-address={HOST}",
            f"--num-cpus={self.cpus}",
            "--num-gpus=0",
            f"--object-store-memory={100 * 1024 * 1024}",
            f"--object-manager-port={ports[0]}",
            f"--node-manager-port={ports[1]}",
            f"--dashboard-agent-listen-port={ports[2]}",
            f"--dashboard-agent-grpc-port={ports[3]}",
            f"--runtime-env-agent-port={ports[4]}",
            f"--metrics-export-port={ports[5]}",
            f"--worker-port-list={worker_ports}",
            "--disable-usage-stats",
            "--log-style=record",
            "--log-color=false",
        ]
        log = self.temp_dir / f"{name}.log"
        with open(log, "wb") as out:
            proc = subprocess.Popen(
                cmd,
                stdout=out,
                stderr=subprocess.STDOUT,
                stdin=subprocess.DEVNULL,
                env=self.environ() if head else self._node_env(),
                start_new_session=True,
            )
        node = Node(name, proc, log)
        self.nodes.append(node)
        return node

    def start(self, timeout: float = 300.0) -> LocalCluster:
        """Start the head, then the workers one after the other; return once every node is up.

        Nodes start one at a time: two nodes starting at once on one machine share the session's
        folder, and one of them can wait for the other's start-up to finish anyway.
        """
        t0 = time.perf_counter()
        self.port = free_ports(1)[0]
        head = self._start(
            "head",
            ["--head", f"--port={self.port}", "--include-dashboard=false", f"--temp-dir={self.temp_dir}"],
            head=True,
        )
        self._wait_up(head, timeout)
        for k in range(self.workers):
            self._wait_up(self._start(f"worker{k + 1}", [f"--address={self.address}"], head=False), timeout)
        self.started_in = time.perf_counter() - t0
        return self

    def _wait_up(self, node: Node, timeout: float) -> None:
        """Wait until `ray start` reports the node registered with the cluster (or raise)."""
        deadline = time.monotonic() + timeout
        while time.monotonic() < deadline:
            if "Ray runtime started" in node.log.read_text(errors="replace"):
                return
            if node.proc.poll() is not None:
                raise RuntimeError(f"ray node {node.name} exited: {node.log.read_text()[-2000:]}")
            time.sleep(0.2)
        raise RuntimeError(f"the Ray node {node.name} did not start in {timeout:.0f} s")

    def alive_nodes(self) -> int:
        """Nodes the cluster's GCS reports alive (asked by a short-lived driver)."""
        code = (
            "import ray\n"
            f"ray.init(address={self.address!r}, log_to_driver=False)\n"
            "print(sum(1 for n in ray.nodes() if n['Alive']))\n"
        )
        out = subprocess.run(
            [sys.executable, "-c", code], capture_output=True, text=True, env=self.environ(), timeout=300
        )
        return int(out.stdout.strip().splitlines()[-1]) if out.returncode == 0 and out.stdout.strip() else -1

    def kill_node(self, node: Node) -> list[int]:
        """SIGKILL every process of one node (its process tree): the node is lost, not stopped.

        Returns the pids killed, once none of them is alive any more.
        """
        tree = _tree(node.pid)
        _kill(tree, signal.SIGKILL)
        node.proc.wait(timeout=30)
        deadline = time.monotonic() + 30
        while alive(tree) and time.monotonic() < deadline:
            time.sleep(0.05)
        return sorted(tree)

    def stop(self) -> None:
        """End every process this cluster started (workers first, the head last); remove its temp dir.

        SIGTERM to every node's process tree (Ray's graceful stop), then SIGKILL to whatever of
        those processes is left, and to any other process naming the cluster's temp dir.
        """
        trees = [_tree(node.pid) for node in reversed(self.nodes)]
        for tree in trees:
            _kill(tree, signal.SIGTERM)
        deadline = time.monotonic() + 5  # Ray's own drain would wait up to 30 s
        for node in reversed(self.nodes):
            try:
                node.proc.wait(timeout=max(0.1, deadline - time.monotonic()))
            except subprocess.TimeoutExpired:
                pass
        for tree in trees:
            _kill(tree, signal.SIGKILL)
        for node in self.nodes:
            node.proc.wait(timeout=30)
        for pid in self._leftovers():
            try:
                os.kill(pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
        if not os.environ.get("SPG_KEEP_RAY_TMP"):
            shutil.rmtree(self.temp_dir, ignore_errors=True)

    def _leftovers(self) -> list[int]:
        """Processes (not this one) whose command line names this cluster's temp dir."""
        mark = str(self.temp_dir).encode()
        out = []
        for entry in Path("/proc").iterdir():
            if not entry.name.isdigit() or int(entry.name) == os.getpid():
                continue
            try:
                if mark in (entry / "cmdline").read_bytes():
                    out.append(int(entry.name))
            except (PermissionError, FileNotFoundError, ProcessLookupError, OSError):
                continue
        return out
