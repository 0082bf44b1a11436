"""Start and stop `spg llm serve` as a child process (for benchmarks and tests): a bounded wait for
its ready line, then `/v1/models` checked for the model id; stopped with SIGINT (as Ctrl-C), killed
if it does not stop within a few seconds.
"""

from __future__ import annotations

import json
import queue
import signal
import subprocess
import sys
import threading
import time
import urllib.request
from types import TracebackType

from spg.core.errors import SpgError
from spg.llm.serve import READY


class LocalServerError(SpgError):
    """The child server did not come up (its last output lines are in the message)."""


class LocalServer:
    """`with LocalServer() as srv:` -> srv.url (…/v1) and srv.model, the --llm-url / --llm-model pair."""

    def __init__(
        self,
        model: str = "gemma3-270m",
        startup_timeout: float = 120.0,
        threads: int | None = None,
        ctx: int | None = None,
    ):
        self.model_arg = model
        self.startup_timeout = startup_timeout
        self.threads = threads
        self.ctx = ctx  # context tokens (None: the command's default)
        self.url = ""
        self.model = ""
        self.startup_seconds = 0.0
        self._proc: subprocess.Popen[str] | None = None
        self._lines: queue.Queue[str | None] = queue.Queue()
        self._tail: list[str] = []

    def _command(self) -> list[str]:
        cmd = [sys.executable, "-c", "from spg.cli.main import run; run()", "llm", "serve"]
        cmd += ["--model", self.model_arg, "--port", "0"]
        cmd += ["--threads", str(self.threads)] if self.threads else []
        return cmd + (["--ctx", str(self.ctx)] if self.ctx else [])

    def _pump(self) -> None:
        assert self._proc is not None and self._proc.stdout is not None
        for line in self._proc.stdout:
            self._lines.put(line.rstrip("\n"))
        self._lines.put(None)

    def __enter__(self) -> LocalServer:
        t0 = time.monotonic()
        self._proc = subprocess.Popen(
            self._command(),
            stdin=subprocess.DEVNULL,
            stdout=subprocess.PIPE,
            stderr=subprocess.STDOUT,
            text=True,
        )
        threading.Thread(target=self._pump, daemon=True).start()
        try:
            self._wait_ready(t0 + self.startup_timeout)
        except BaseException:
            self.stop()
            raise
        self.startup_seconds = time.monotonic() - t0
        return self

    def _wait_ready(self, deadline: float) -> None:
        while time.monotonic() < deadline:
            try:
                line = self._lines.get(timeout=max(0.05, deadline - time.monotonic()))
            except queue.Empty:
                break
            if line is None:
                raise LocalServerError("spg llm serve exited: " + " | ".join(self._tail[-5:]))
            self._tail.append(line)
            if line.startswith(READY):
                words = line.split()
                self.url = words[words.index("--llm-url") + 1]
                self.model = words[words.index("--llm-model") + 1]
                self._check_models(deadline)
                return
        raise LocalServerError(f"spg llm serve not ready within {self.startup_timeout:g} s")

    def _check_models(self, deadline: float) -> None:
        """GET /v1/models until it lists the model (the socket listens before uvicorn answers)."""
        while time.monotonic() < deadline:
            try:
                with urllib.request.urlopen(self.url + "/models", timeout=5) as resp:  # noqa: S310 - 127.0.0.1
                    ids = [m.get("id") for m in json.loads(resp.read()).get("data", [])]
                if self.model in ids:
                    return
                raise LocalServerError(f"{self.url}/models lists {ids}, not {self.model!r}")
            except OSError:
                time.sleep(0.2)
        raise LocalServerError(f"{self.url}/models did not answer in time")

    def stop(self) -> int | None:
        """SIGINT, then kill after 10 s; the exit status."""
        proc = self._proc
        if proc is None:
            return None
        if proc.poll() is None:
            proc.send_signal(signal.SIGINT)
            try:
                proc.wait(timeout=10)
            except subprocess.TimeoutExpired:
                proc.kill()
                proc.wait(timeout=10)
        return proc.returncode

    def __exit__(
        self, exc_type: type[BaseException] | None, exc: BaseException | None, tb: TracebackType | None
    ) -> None:
        self.stop()
