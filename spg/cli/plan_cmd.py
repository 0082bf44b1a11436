"""`spg plan`: the top-k plans found for one demonstration, with their rewards."""

from __future__ import annotations

import json
from pathlib import Path

import typer
from rich.table import Table

from spg.cli.app import app
from spg.cli.console import stdout_console
from spg.cli.options import LEARN_DEFAULTS, plan_config, search_help
from spg.plan.variants import DEFAULT_VARIANT


@app.command("plan")
def plan(
    demo: Path = typer.Argument(..., help="A demo.json (or its folder)."),
    library: Path = typer.Option(..., "--library", help="Library whose concepts become macro-actions."),
    search: str = typer.Option(DEFAULT_VARIANT, "--search", help=search_help()),
    expansions: int = typer.Option(LEARN_DEFAULTS.plan.expansions, "--expansions"),
    k: int = typer.Option(LEARN_DEFAULTS.plan.k, "--k", help="How many plans to print."),
    seed: int = typer.Option(0, "--seed"),
    png: Path | None = typer.Option(
        None, "--png", help="Picture: the best plan's result beside the demo's last frame."
    ),
    as_json: bool = typer.Option(False, "--json"),
    analytic: bool = typer.Option(
        False, "--analytic", help="Analytic move_head and the oracle pruning stand-in."
    ),
    neural_dir: Path | None = typer.Option(None, "--neural-dir"),
) -> None:
    """Search the plans that best explain a demonstration with the library's concepts."""
    from spg.demos.schema import load_demonstration
    from spg.library import load_library
    from spg.plan.api import plan_demonstration

    path = demo / "demo.json" if demo.is_dir() else demo
    if not path.exists():
        raise FileNotFoundError(f"{path}: no such demonstration file")
    d = load_demonstration(path)
    lib = load_library(library, missing_ok=False)
    result = plan_demonstration(
        d, lib.concepts(), plan_config(search, expansions, analytic, neural_dir, seed, k)
    )
    if png is not None:
        from spg.plan.picture import plan_picture

        plan_picture(d, lib.concepts(), result, png)
    if as_json:
        print(
            json.dumps(
                {
                    "demo": str(path),
                    "verdict": result.verdict,
                    "explained": result.explained,
                    "expansions": result.expansions,
                    "seconds": result.wall_time,
                    "plans": [
                        {
                            "reward": p.reward,
                            "matched": p.placements_matched,
                            "expected": p.placements_expected,
                            "actions": [str(a) for a in p.actions],
                        }
                        for p in result.plans
                    ],
                }
            )
        )
        return
    out = stdout_console()
    out.print(f"{path}: {d.instruction!r}")
    t = Table("#", "reward", "matched", "plan")
    for i, p in enumerate(result.plans, 1):
        t.add_row(str(i), f"{p.reward:.2f}", f"{p.placements_matched}/{p.placements_expected}", str(p))
    out.print(t)
    out.print(
        f"{result.verdict} ({result.variant}, {result.expansions} expansions, {result.wall_time:.2f} s)"
    )
    if png is not None:
        out.print(f"picture: {png}")
