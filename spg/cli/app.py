"""The typer application object; command modules attach themselves to it."""

import typer

app = typer.Typer(
    name="spg",
    no_args_is_help=True,
    add_completion=False,
    pretty_exceptions_enable=False,
    help="Sketch-Plan-Generalize: learn spatial concepts as programs from demonstrations.",
)
