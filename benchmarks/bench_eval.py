"""Benchmark the evaluation: the paper's programs as the learned library, Datasets I, II, III.

Times three modes: the analytic lattice; physics with the fast path (tasks whose learned trace
equals the gold trace skip the PyBullet runs); physics without the fast path (every task runs
both calls in PyBullet). Prints per mode: tasks, wall time, time per task, and the measured
IoU (which must be 1.00: the learned programs are the gold ones).

    .venv/bin/python benchmarks/bench_eval.py [--per-size N] [--datasets I,II,III] [--modes lattice,fast,physics]
"""

from __future__ import annotations

import argparse
import time

from rich.console import Console
from rich.table import Table

from spg.eval.evaluate import evaluate
from spg.eval.reference import paper_library
from spg.eval.results import EvalConfig
from spg.eval.scoring import physics_available
from spg.eval.tables import paper_tables, rich_table

MODES = {
    "lattice": dict(physics=False),
    "fast": dict(physics=True, fast_path=True),
    "physics": dict(physics=True, fast_path=False),
}


def main() -> None:
    """Run the benchmark and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--per-size", type=int, default=None, help="scenes per size (default: 2 for I/II, 1 for III)"
    )
    ap.add_argument("--datasets", default="I,II,III")
    ap.add_argument("--modes", default="lattice,fast,physics")
    ap.add_argument("--tables", action="store_true", help="also print the paper's tables for the last mode")
    args = ap.parse_args()
    console = Console()
    libs = {"I": paper_library("I"), "II": paper_library("II")}
    datasets = tuple(args.datasets.split(","))
    out = Table(title="Evaluation of the paper's programs as a learned library")
    for col in ("mode", "tasks", "accuracy checks", "wall s", "ms / task", "min IoU", "physics"):
        out.add_column(col, justify="right")
    report = None
    for mode in args.modes.split(","):
        if MODES[mode].get("physics") and not physics_available():
            console.print(f"[yellow]{mode}: skipped, spg.world.tabletop not available[/]")
            continue
        t0 = time.perf_counter()
        report = evaluate(libs, datasets, EvalConfig(per_size=args.per_size, **MODES[mode]), progress=False)
        wall = time.perf_counter() - t0
        task_s = sum(t.seconds for t in report.tasks)
        ious = f"{min(s.iou.mean for s in report.summaries):.3f}"
        out.add_row(
            mode,
            str(len(report.tasks)),
            str(len(report.accuracies)),
            f"{wall:.1f}",
            f"{1e3 * task_s / max(1, len(report.tasks)):.1f}",
            ious,
            str(report.physics_used),
        )
    console.print(out)
    console.print("ms / task excludes the program-accuracy checks (lattice, sizes 1..10, 2 seeds).")
    if args.tables and report is not None:
        for t in paper_tables(report):
            console.print(rich_table(t))


if __name__ == "__main__":
    main()
