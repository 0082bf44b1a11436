"""`spg demo`: the main job, end to end, with a report."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

import typer

from spg.cli.app import app
from spg.cli.console import stdout_console, styled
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
    import dataclasses

    from spg.agent.report import instruction_following_section
    from spg.baselines.demo import demo_baselines
    from spg.demos.hand_report import hand_demos_section
    from spg.eval.main_job import DemoConfig, new_run_dir, run_main_job
    from spg.eval.mcts_variants import VariantsConfig, mcts_variants_section
    from spg.goal.report_section import goal_planning_section
    from spg.library.noise_sweep import noise_section
    from spg.perception.report import perception_section
    from spg.robot.report import robot_section
    from spg.scale import cost_curves_section

    out = stdout_console()
    run_dir = new_run_dir(runs)
    out.print(f"run folder: {run_dir}")

    def on_step(rec: ConceptRecord, i: int, n: int) -> None:
        ok = styled(("ok", "green"), f" {rec.score:.3f}")
        status = ok if rec.ok else styled(("failed", "red"), f" {rec.message}")
        out.print(styled(f"  {i:2d}/{n} {rec.learned_as:22s} ", status, f" {rec.seconds:5.2f} s"))

    cfg = DemoConfig(
        seed=seed,
        images=images,
        parallel=parallel_config(workers, "processes", None),
        baselines=demo_baselines,
    )
    cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, instruction_following_section))
    if mcts_variants:
        section = mcts_variants_section(
            VariantsConfig(seed=seed), cfg.neural_dir, analytic=not cfg.neural, parallel=cfg.parallel
        )
        cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, section))
    cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, perception_section))
    cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, hand_demos_section))
    cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, goal_planning_section))
    cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, noise_section))
    cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, robot_section))
    cfg = dataclasses.replace(cfg, extra_sections=(*cfg.extra_sections, cost_curves_section))
    # These read only the run folder (or nothing of it): they run while the neural modules pre-train.
    cfg = dataclasses.replace(
        cfg, alongside=(perception_section, hand_demos_section, noise_section, robot_section)
    )
    report = run_main_job(run_dir, cfg, log=lambda m: out.print(styled((m, "bold"))), on_step=on_step)
    out.print(f"report: {report}")
    out.print(f"run folder: {run_dir}")
