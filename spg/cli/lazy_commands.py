"""Register only what a run needs, so `spg do ...` and `spg --help` do not import every command's
dependencies.

`spg --help` (or `spg` alone) registers placeholders holding each command's name and the first
paragraph of its help (spg.cli.command_index), which is all the top-level help prints; `spg do`,
`spg sketch` and `spg execute` import their own module only; anything else (a group such as
`spg library ...`, a command not listed) registers every command (spg.cli.commands).
"""

from __future__ import annotations

import importlib
from typing import Callable, Sequence

from spg.cli.app import app

# command -> the modules that define it; a second, light module keeps typer's command group
# (typer makes an app of one command that command itself).
ONLY: dict[str, tuple[str, ...]] = {
    "do": ("do_cmd", "sketch_cmd"),
    "sketch": ("sketch_cmd", "do_cmd"),
    "execute": ("execute_cmd", "sketch_cmd"),
}
TOP_HELP = ("--help", "-h")


def _placeholder(name: str) -> Callable[[], None]:
    def placeholder() -> None:
        raise RuntimeError(f"the placeholder of `spg {name}` ran: register the real command")

    return placeholder


def _registered() -> set[str]:
    """Names of the commands and groups on `app` now."""
    names = {c.name for c in app.registered_commands if c.name}
    return names | {g.name for g in app.registered_groups if g.name}


def _drop_placeholders() -> None:
    app.registered_commands[:] = [
        c for c in app.registered_commands if getattr(c.callback, "__name__", "") != "placeholder"
    ]


def register_for(argv: Sequence[str]) -> None:
    """Import the command modules the first argument needs (all of them when unsure)."""
    if not argv or argv[0] in TOP_HELP:
        from spg.cli.command_index import COMMANDS

        have = _registered()
        for name, first_paragraph in COMMANDS:
            if name not in have:
                app.command(name, help=first_paragraph)(_placeholder(name))
        return
    _drop_placeholders()
    modules = ONLY.get(argv[0])
    if modules is None:
        from spg.cli import commands  # noqa: F401  (registers every command on `app`)

        return
    for m in modules:
        importlib.import_module(f"spg.cli.{m}")
