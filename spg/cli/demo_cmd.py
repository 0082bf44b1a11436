"""`spg demo`: the main job, end to end, with a report."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from spg.cli.app import app
from spg.cli.console import stdout_console
from spg.cli.options import WORKERS_HELP, parallel_config

if TYPE_CHECKING:
    from spg.library.curriculum import ConceptRecord


@app.command("demo")
def demo(
    runs: Path = typer.Option(Path("runs"), "--runs", help="Where run folders are created."),
    seed: int = typer.Option(0, "--seed"),
    images: bool = typer.Option(
        True, "--images/--no-images", help="Render RGB-D keyframes of the demonstrations."
    ),
    mcts_variants: bool = typer.Option(
        True,
        "--mcts-variants/--no-mcts-variants",
        help="Also measure program accuracy against the expansion budget (about 80 s).",
    ),
    workers: int | None = typer.Option(None, "--workers", help=WORKERS_HELP),
) -> None:
    """Generate data, learn the curriculum (I and II), evaluate (I, II, III), write runs/<time>/report.html."""
    from spg.pipeline.demo import demo_config
    from spg.pipeline.demo_job import new_run_dir, run_main_job

    out = stdout_console()
    run_dir = new_run_dir(runs)
    out.print(f"run folder: {run_dir}")

    def on_step(rec: ConceptRecord, i: int, n: int) -> None:
        status = f"[green]ok[/] {rec.score:.3f}" if rec.ok else f"[red]failed[/] {rec.message}"
        out.print(f"  {i:2d}/{n} {rec.learned_as:22s} {status} {rec.seconds:5.2f} s")

    cfg = demo_config(
        seed,
        images,
        parallel_config(workers, "processes", None),
        skip=() if mcts_variants else ("mcts_variants",),
    )
    report = run_main_job(run_dir, cfg, log=lambda m: out.print(f"[bold]{m}[/]"), on_step=on_step)
    out.print(f"report: {report}")
    out.print(f"run folder: {run_dir}")
