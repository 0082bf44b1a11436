"""`spg studio` as a user starts it: it prints its address and serves the API; a port in use is refused."""

from __future__ import annotations

import re
import socket
import subprocess
import sys
from pathlib import Path

import pytest

from spg.core.errors import BadInputError
from spg.studio.api import Studio, StudioConfig
from spg.studio.server import StudioServer
from tests.studio.conftest import call


def _spg_studio(*args: object) -> subprocess.Popen[str]:
    """Start `spg studio` in a subprocess."""
    return subprocess.Popen(
        [sys.executable, "-c", "from spg.cli.main import run; run()", "studio", *map(str, args)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )


def test_studio_serves_on_localhost_and_stops(tmp_path: Path) -> None:
    proc = _spg_studio("--port", 0, "--workspace", tmp_path / "ws", "--analytic")
    try:
        assert proc.stdout is not None
        line = proc.stdout.readline()
        found = re.search(r"http://127\.0\.0\.1:(\d+)/", line)
        assert found, line + (proc.stderr.read() if proc.poll() is not None and proc.stderr else "")
        status, world = call(found.group(0) + "api/world")
        assert status == 200 and world["edge"] == 0.05
        status, lib = call(found.group(0) + "api/library")
        assert (
            status == 200
            and lib["library"] == str(tmp_path / "ws" / "library.json")
            and lib["concepts"] == {}
        )
    finally:
        proc.terminate()
        proc.wait(timeout=30)


def test_a_port_in_use_is_a_bad_input_naming_it(tmp_path: Path) -> None:
    studio = Studio(StudioConfig(tmp_path, tmp_path / "library.json"))
    with socket.socket() as taken:
        taken.bind(("127.0.0.1", 0))
        taken.listen()
        port = taken.getsockname()[1]
        with pytest.raises(BadInputError, match=rf"--port {port}: cannot listen on 127.0.0.1:{port}"):
            StudioServer(studio, port)
