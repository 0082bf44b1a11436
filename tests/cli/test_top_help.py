"""`spg --help` is drawn from the command index without typer: same commands, no command module imported."""

import subprocess
import sys

from spg.cli.command_index import COMMANDS
from tests.cli.conftest import run_in_process


def test_top_help_lists_the_index_and_the_options():
    out = run_in_process("--help")
    assert out.returncode == 0 and out.stderr == ""
    assert "Usage: spg [OPTIONS] COMMAND [ARGS]..." in out.stdout
    assert "--help" in out.stdout
    lines = out.stdout.splitlines()
    for name, _ in COMMANDS:
        assert any(line.startswith(f"│ {name} ") for line in lines), name


def test_top_help_imports_neither_typer_nor_a_command():
    code = (
        "import sys; sys.argv = ['spg', '--help']\n"
        "from spg.cli.main import run\n"
        "try:\n    run()\nexcept SystemExit as e:\n    assert e.code == 0\n"
        "bad = [m for m in sys.modules if m == 'typer' or m.startswith(('spg.cli.do_cmd', 'spg.agent', 'torch'))]\n"
        "print('BAD', bad, file=sys.stderr)\n"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert "BAD []" in out.stderr, out.stderr


def test_other_help_is_still_typers():
    out = run_in_process("sketch", "--help")
    assert out.returncode == 0
    assert "INSTRUCTION" in out.stdout.upper()


def test_an_unknown_option_is_still_an_error():
    out = run_in_process("--helpp")
    assert out.returncode != 0
