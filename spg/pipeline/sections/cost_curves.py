"""The `spg demo` report's cost-curves section: a small, fast run of benchmarks/bench_scale.py."""

from __future__ import annotations

import textwrap
from collections.abc import Callable
from pathlib import Path

from spg.eval.cost_curves import CostCurves, CurvesConfig, measure, plot_curves
from spg.parallel import default_workers
from spg.pipeline.report import ExtraSection

# Small enough for the demo (about 15 s on 2 cores): 5 concepts' test tasks, libraries up to 150.
DEMO_CURVES = CurvesConfig(
    workers=(1, 2),
    eval_concepts=("tower", "row", "staircase", "pyramid", "arch_bridge"),
    eval_per_size=1,
    library_sizes=(15, 50, 150),
    unpruned_max=50,
    demo_sizes=(3, 10, 20),
)


def cost_curves_section(
    run_dir: Path, log: Callable[[str], None], config: CurvesConfig = DEMO_CURVES
) -> ExtraSection:
    """Measure the curves (worker counts capped at the machine's cores), plot them, tabulate them."""
    cores = default_workers()
    workers = tuple(sorted({min(w, cores) for w in config.workers}))
    log("cost curves: evaluation against workers, learning against library and demonstration size")
    curves = measure(CurvesConfig(**{**config.__dict__, "workers": workers}), log=lambda m: log(f"  {m}"))
    png = plot_curves(curves, run_dir / "scale" / "cost_curves.png")
    text = (
        f"A small run of benchmarks/bench_scale.py on this machine ({cores} cores): the same tasks on "
        "1 and on more worker processes (every task seeded by itself, so the results are identical); "
        "learning staircase with synthetic concepts added to the library, the macros a demonstration "
        "cannot use pruned before the search (spg.plan.relevance) or all offered; learning row from "
        "larger demonstrations. `python benchmarks/bench_scale.py` runs the full sizes "
        "(255 evaluation tasks, 1 000 concepts)."
    )
    return ExtraSection(
        "Cost curves",
        "\n".join([textwrap.fill(text, 100), "", *lines(curves)]),
        images=(("seconds against workers, library size and demonstration size", png),),
        data=curves.to_json(),
        preformatted=True,
    )


def lines(curves: CostCurves) -> list[str]:
    """The three curves as plain-text tables."""
    out = ["evaluation against workers:", "  workers  tasks  seconds  ratio to the first"]
    out += [f"  {p.workers:7d}  {p.tasks:5d}  {p.seconds:7.1f}  {p.ratio:5.2f}" for p in curves.eval]
    out += ["", "learning staircase against library size:", "  concepts  macros        seconds  learned"]
    out += [
        f"  {p.concepts:8d}  {'pruned' if p.pruned else 'all offered':12s}  {p.seconds:7.2f}  {p.learned}"
        for p in curves.library
    ]
    out += ["", "learning row against demonstration size:", "  blocks  sizes       seconds  learned"]
    out += [
        f"  {p.blocks:6d}  {', '.join(map(str, p.sizes)):10s}  {p.seconds:7.2f}  {p.learned}"
        for p in curves.demo_size
    ]
    return out
