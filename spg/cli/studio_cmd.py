"""`spg studio`: a local web page to demonstrate by hand, learn the concept and watch it run."""

from __future__ import annotations

import sys
from pathlib import Path

import typer

from spg.cli.app import app
from spg.cli.console import stderr_console, stdout_console, styled


@app.command("studio")
def studio(
    port: int = typer.Option(8765, "--port", help="Port on 127.0.0.1 (0: any free port)."),
    library: Path | None = typer.Option(
        None, "--library", help="Library to learn into and run from (default WORKSPACE/library.json)."
    ),
    workspace: Path = typer.Option(
        Path("spg-studio"), "--workspace", help="Folder of the saved demonstrations (demos/<concept>/...)."
    ),
    analytic: bool = typer.Option(
        False,
        "--analytic",
        help="Learn with the analytic move_head and the oracle pruning stand-in instead of the neural modules.",
    ),
    neural_dir: Path | None = typer.Option(
        None, "--neural-dir", help="Checkpoints (default .spg/neural; trained if missing)."
    ),
    verbose: bool = typer.Option(False, "--verbose", help="Log every request."),
) -> None:
    """Serve the studio on 127.0.0.1: place blocks in 3-D, save demonstrations, learn, run and replay."""
    from spg.cli.options import plan_config
    from spg.library.learner import LearnConfig
    from spg.studio.api import Studio, StudioConfig
    from spg.studio.server import StudioServer

    err = stderr_console()
    config = StudioConfig(
        workspace=workspace,
        library=library or workspace / "library.json",
        learn=lambda: LearnConfig(plan=plan_config("mcts+l+p", 5000, analytic, neural_dir)),
    )
    server = StudioServer(
        Studio(config), port, log=(lambda m: err.print(styled((m, "dim")))) if verbose else print_nothing
    )
    stdout_console().print(
        f"SPG studio on {server.url} (demonstrations in {workspace}, library {config.library}); Ctrl-C stops it"
    )
    sys.stdout.flush()  # the address must reach a pipe (a script waiting for it) before serving
    try:
        server.serve_forever()
    except KeyboardInterrupt:
        pass
    finally:
        server.close()


def print_nothing(_message: str) -> None:
    """A log that drops its messages."""
