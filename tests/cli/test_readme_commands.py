"""Every `spg …` command in the README's and docs/*.md's code blocks names a real command and only
options that command has, and `spg <command> --help` answers (so the documentation cannot drift
from the CLI: a renamed option fails here). The README's own commands also run, in
tests/cli/test_readme_tour.py."""

from __future__ import annotations

import re
import shlex
from pathlib import Path
from typing import Any

import pytest
import typer
from typer.testing import CliRunner

import spg.cli.commands  # noqa: F401  (registers the commands on the app)
from spg.cli.app import app

ROOT = Path(__file__).resolve().parents[2]
PAGES = (ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md")))
BLOCK = re.compile(r"```(?:bash|sh|console)?\n(.*?)```", re.S)


def _commands() -> list[tuple[str, str]]:
    """(page, command line) for every line of a code block that runs `spg`."""
    out = []
    for page in PAGES:
        for block in BLOCK.findall(page.read_text()):
            for line in block.replace("\\\n", " ").splitlines():
                line = line.strip()
                if line.startswith("spg "):
                    out.append((page.name, line))
    return out


COMMANDS = _commands()


def _is_group(cmd: Any) -> bool:
    """Whether a command has subcommands (typer vendors its own click: no isinstance)."""
    return isinstance(getattr(cmd, "commands", None), dict)


def _resolve(words: list[str]) -> tuple[Any, list[str], list[str]]:
    """The (click) command the words name, the subcommand path, and the words left for it."""
    cmd = typer.main.get_command(app)
    path: list[str] = []
    while _is_group(cmd) and words and words[0] in cmd.commands:
        path.append(words[0])
        cmd = cmd.commands[words[0]]
        words = words[1:]
    return cmd, path, words


def test_the_readme_has_commands():
    assert (
        sum(page == "README.md" for page, _ in COMMANDS) >= 8
    )  # the tour; tests/cli/test_readme_tour.py runs them


@pytest.mark.parametrize(("page", "line"), COMMANDS, ids=[f"{p}:{c[:60]}" for p, c in COMMANDS])
def test_every_documented_command_and_option_exists(page, line):
    words = shlex.split(line, comments=True)[1:]
    cmd, path, rest = _resolve(words)
    assert path and not _is_group(cmd), f"{page}: `{line}` names no command"
    known = {o for p in cmd.params for o in (*p.opts, *p.secondary_opts)}
    used = {w.split("=", 1)[0] for w in rest if w.startswith("-") and w != "-" and not w[1:2].isdigit()}
    assert used <= known, f"{page}: `spg {' '.join(path)}` has no option {sorted(used - known)}"
    result = CliRunner().invoke(app, [*path, "--help"])
    assert result.exit_code == 0, result.output
