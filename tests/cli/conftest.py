"""Run the real `spg` entry point in a subprocess, as a user would."""
import subprocess
import sys

import pytest


@pytest.fixture
def spg():
    def call(*args, check=None):
        proc = subprocess.run([sys.executable, "-c", "from spg.cli.main import run; run()", *map(str, args)],
                              capture_output=True, text=True, timeout=600)
        if check is not None:
            assert (proc.returncode == 0) == check, proc.stdout + proc.stderr
        return proc
    return call
