"""Registers every command module on the `spg` app."""

from spg.cli import (
    baseline_cmd,  # noqa: F401
    demo_cmd,  # noqa: F401
    demos_cmd,  # noqa: F401
    do_cmd,  # noqa: F401
    eval_cmd,  # noqa: F401
    execute_cmd,  # noqa: F401
    learn_cmd,  # noqa: F401
    learn_color_cmd,  # noqa: F401
    library_cmd,  # noqa: F401
    llm_cmd,  # noqa: F401
    perceive_cmd,  # noqa: F401
    plan_cmd,  # noqa: F401
    pretrain_cmd,  # noqa: F401
    sketch_cmd,  # noqa: F401
    studio_cmd,  # noqa: F401
)
from spg.cli.app import app

app.add_typer(library_cmd.app, name="library")
app.add_typer(demos_cmd.app, name="demos")
app.add_typer(baseline_cmd.app, name="baseline")
app.add_typer(llm_cmd.app, name="llm")
