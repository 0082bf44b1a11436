"""Registers every command module on the `spg` app."""

from spg.cli import (  # noqa: F401
    baseline_cmd,
    demo_cmd,
    demos_cmd,
    eval_cmd,
    execute_cmd,
    learn_cmd,
    library_cmd,
    plan_cmd,
    pretrain_cmd,
    sketch_cmd,
)
from spg.cli.app import app

app.add_typer(library_cmd.app, name="library")
app.add_typer(demos_cmd.app, name="demos")
app.add_typer(baseline_cmd.app, name="baseline")
