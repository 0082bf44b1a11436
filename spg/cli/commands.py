"""Registers every command module on the `spg` app."""

from spg.cli import (  # noqa: F401
    demo_cmd,
    demos_cmd,
    eval_cmd,
    execute_cmd,
    learn_cmd,
    learn_color_cmd,
    library_cmd,
    perceive_cmd,
    plan_cmd,
    pretrain_cmd,
)
from spg.cli.app import app

app.add_typer(library_cmd.app, name="library")
app.add_typer(demos_cmd.app, name="demos")
