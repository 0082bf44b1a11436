"""Registers every command module on the `spg` app."""

import spg.cli.studio_cmd  # noqa: F401
from spg.cli import demo_cmd, demos_cmd, eval_cmd, execute_cmd, learn_cmd, library_cmd, plan_cmd, pretrain_cmd  # noqa: F401
from spg.cli.app import app

app.add_typer(library_cmd.app, name="library")
app.add_typer(demos_cmd.app, name="demos")
