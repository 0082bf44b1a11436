"""Run the real `spg` entry point (spg.cli.main.run) as a user would, in this process.

`run()` is called with the arguments on sys.argv, its stdout and stderr captured and its
SystemExit turned into the exit code, exactly what a subprocess would report; running in
process saves each call a fresh interpreter importing torch, PyBullet and spg (a second or
more per call, some 60 calls). The few tests that need a real process (an interrupt, a
server) start one themselves.
"""

import contextlib
import io
import subprocess
import sys

import pytest

from spg.cli.main import run


def run_in_process(*args: object) -> subprocess.CompletedProcess[str]:
    """`spg ARGS` in this process: exit code, stdout and stderr as a subprocess would give them."""
    out, err = io.StringIO(), io.StringIO()
    argv = ["spg", *map(str, args)]
    saved = sys.argv
    code: int | str | None = 0
    try:
        sys.argv = argv
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                run()
            except SystemExit as exc:
                code = exc.code
    finally:
        sys.argv = saved
    if isinstance(code, str):  # sys.exit("message"): printed, exit status 1
        err.write(code + "\n")
        code = 1
    return subprocess.CompletedProcess(argv, code or 0, out.getvalue(), err.getvalue())


@pytest.fixture
def spg():
    def call(*args, check=None):
        proc = run_in_process(*args)
        if check is not None:
            assert (proc.returncode == 0) == check, proc.stdout + proc.stderr
        return proc

    return call


@pytest.fixture(scope="session")
def lattice_datasets_cli(tmp_path_factory):
    from tests.library.conftest import write_lattice_dataset

    return write_lattice_dataset(tmp_path_factory.mktemp("cli_datasets"), "I")
