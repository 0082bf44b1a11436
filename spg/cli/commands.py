"""Registers every command module on the `spg` app."""

from spg.cli import (
    baseline_cmd,
    demos_cmd,
    library_cmd,
)  # noqa: F401
from spg.cli.app import app

app.add_typer(library_cmd.app, name="library")
app.add_typer(demos_cmd.app, name="demos")
app.add_typer(baseline_cmd.app, name="baseline")
