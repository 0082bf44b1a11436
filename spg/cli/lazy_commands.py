"""Register only the command a run asks for, so `spg do ...` does not import every command's dependencies.

`spg --help`, a group (`spg library ...`) or a command not listed here registers everything
(spg.cli.commands).
"""

from __future__ import annotations

import importlib
from typing import Sequence

# command -> the modules that define it; a second, light module keeps typer's command group
# (typer makes an app of one command that command itself).
ONLY: dict[str, tuple[str, ...]] = {
    "do": ("do_cmd", "sketch_cmd"),
    "sketch": ("sketch_cmd", "do_cmd"),
    "execute": ("execute_cmd", "sketch_cmd"),
}


def register_for(argv: Sequence[str]) -> None:
    """Import the command modules the first argument needs (all of them when unsure)."""
    modules = ONLY.get(argv[0]) if argv else None
    if modules is None:
        from spg.cli import commands  # noqa: F401  (registers every command on `app`)

        return
    for m in modules:
        importlib.import_module(f"spg.cli.{m}")
