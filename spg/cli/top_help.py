"""`spg --help` without typer's help renderer: the command index (spg.cli.command_index) in the
same panels typer draws, with rich's console, panel and table only.

typer renders help with typer.rich_utils, which imports rich's markdown (markdown-it), syntax,
traceback and pretty modules: twice the cost of importing typer itself. The top-level help is
a fixed list of commands, so it is drawn here instead; every other help (`spg do --help`, a
group's help) is still typer's.
"""

from __future__ import annotations

from typing import TextIO

from spg.cli.command_index import COMMANDS

USAGE = "Usage: spg [OPTIONS] COMMAND [ARGS]..."
# The application's help (spg.cli.app uses it).
DESCRIPTION = "Sketch-Plan-Generalize: learn spatial concepts as programs from demonstrations."


def print_top_help(file: TextIO | None = None) -> None:
    """Print the top-level help: usage, description, the --help option and the command index."""
    from rich import box
    from rich.console import Console
    from rich.panel import Panel
    from rich.table import Table
    from rich.text import Text

    console = Console(file=file, highlight=False, markup=False)  # every string prints as it is
    console.print()
    console.print(Text(" " + USAGE, style="yellow"))
    console.print()
    console.print(" " + DESCRIPTION)
    console.print()
    options = Table.grid(padding=(0, 2))
    options.add_row(Text("--help", style="bold cyan"), Text("Show this message and exit."))
    console.print(Panel(options, title="Options", title_align="left", box=box.ROUNDED, border_style="dim"))
    commands = Table.grid(padding=(0, 2))
    commands.add_column(no_wrap=True)
    commands.add_column()
    for name, first_paragraph in COMMANDS:
        commands.add_row(Text(name, style="bold cyan"), Text(" ".join(first_paragraph.split())))
    console.print(Panel(commands, title="Commands", title_align="left", box=box.ROUNDED, border_style="dim"))
