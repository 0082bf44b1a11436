"""The typer application object; command modules attach themselves to it."""

import typer

from spg.cli.top_help import DESCRIPTION

app = typer.Typer(
    name="spg",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    help=DESCRIPTION,
)
