"""Run the real `spg` entry point in a subprocess, as a user would."""

import subprocess
import sys

import pytest


@pytest.fixture
def spg():
    def call(*args, check=None):
        proc = subprocess.run(
            [sys.executable, "-c", "from spg.cli.main import run; run()", *map(str, args)],
            capture_output=True,
            text=True,
            timeout=600,
        )
        if check is not None:
            assert (proc.returncode == 0) == check, proc.stdout + proc.stderr
        return proc

    return call


@pytest.fixture(scope="session")
def lattice_datasets_cli(tmp_path_factory):
    from tests.library.conftest import write_lattice_dataset

    return write_lattice_dataset(tmp_path_factory.mktemp("cli_datasets"), "I")
