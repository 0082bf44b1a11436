"""`spg --help` prints the command index without importing the commands: the index must be the real list."""

import typer

from spg.cli import commands  # noqa: F401  (every real command registered)
from spg.cli.app import app
from spg.cli.command_index import COMMANDS
from tests.cli.conftest import run_in_process


def test_index_equals_the_registered_commands():
    real = typer.main.get_command(app)
    assert isinstance(real, typer.core.TyperGroup)
    listed = [
        (name, (cmd.help or "").strip().split("\n\n")[0])
        for name, cmd in real.commands.items()
        if getattr(cmd.callback, "__name__", "") != "placeholder"
    ]
    assert listed == list(COMMANDS), "a command was added or renamed: run python -m spg.cli.command_index"


def test_top_help_lists_every_command_and_the_real_commands_still_run():
    out = run_in_process("--help")
    assert out.returncode == 0
    for name, _ in COMMANDS:
        assert name in out.stdout
    after = run_in_process("sketch", "build a tower of size 3 using red cubes")
    assert after.returncode == 0, after.stderr
    assert "tower(3, filter('red', 'cube'))" in after.stdout
