"""Fixtures: a STUB LLM server (tests/llm/stub_server.py) and exact lattice demonstrations."""

import numpy as np
import pytest

from spg.concepts import paper_concepts
from spg.demos.schema import save_demonstration
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import TaskSpec
from tests.llm.stub_server import StubLLM


@pytest.fixture
def stub_llm():
    with StubLLM() as stub:
        yield stub


@pytest.fixture(scope="session")
def tower_demos(tmp_path_factory):
    """Three exact tower demonstrations (sizes 3, 4, 5) written as demo.json files."""
    root = tmp_path_factory.mktemp("tower")
    gt = paper_concepts()
    for n in (3, 4, 5):
        rng = np.random.default_rng([5, n])
        demo = lattice_demo(gt, TaskSpec("tower", (n,), "red", "cube"), rng, program="tower")
        save_demonstration(demo, root / f"tower_{n}" / "demo.json")
    return root


@pytest.fixture
def spg_cli():
    """The real `spg` entry point, in this process (it reaches the stub over 127.0.0.1)."""
    from tests.cli.conftest import run_in_process

    def call(*args):
        return run_in_process(*args)

    return call


@pytest.fixture
def spg_inproc(capsys, monkeypatch):
    """The real `spg` entry point (spg.cli.main.run) in this process: (exit code, stdout, stderr).

    In-process so the STUB server's thread answers it and no interpreter start-up is paid.
    """
    import sys

    from spg.cli.main import run

    def call(*args):
        monkeypatch.setattr(sys, "argv", ["spg", *map(str, args)])
        capsys.readouterr()
        try:
            run()
            code = 0
        except SystemExit as exc:
            code = exc.code if isinstance(exc.code, int) else 1
        out = capsys.readouterr()
        return code, out.out, out.err

    return call
