"""Benchmark the MCTS variants (paper figure "MCTS Variants"): program accuracy vs expansion budget.

Dataset I learning demonstrations are recorded with physics into a temporary folder; the whole
curriculum is learned once per (variant, budget) with the neural move_head and pi_neural
(--analytic: their analytic counterparts). Prints the accuracy per budget per variant and the
first budget reaching each variant's best accuracy beside the paper's (MCTS+L+P 0.933 at 4 000,
MCTS+L-P 512 000), and saves the plot.

    .venv/bin/python benchmarks/bench_mcts_variants.py [--analytic] [--large] [--out mcts_variants.png]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

from spg.demos.datasets import write_datasets
from spg.eval.mcts_variants import (
    LABELS,
    VariantsConfig,
    first_budget_at_best,
    plot_curve,
    summary_rows,
    variants_curve,
)

LARGE = (30_000, 100_000)


def _budgets(text: str, large: bool) -> tuple[int, ...]:
    """Comma-separated budgets, plus 30 000 and 100 000 with --large."""
    base = tuple(int(b) for b in text.split(",") if b.strip())
    return tuple(sorted(set(base + (LARGE if large else ()))))


def main() -> None:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--analytic", action="store_true", help="analytic move_head and policy instead of the neural ones"
    )
    ap.add_argument("--budgets", default=",".join(map(str, VariantsConfig().budgets)))
    ap.add_argument("--large", action="store_true", help="also budgets 30 000 and 100 000")
    ap.add_argument("--variants", default=",".join(VariantsConfig().variants))
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", type=Path, default=Path("mcts_variants.png"), help="where the plot is saved")
    ap.add_argument("--json", type=Path, default=None, help="also save the curve as JSON")
    args = ap.parse_args()
    out = Console(width=200)
    config = VariantsConfig(
        budgets=_budgets(args.budgets, args.large), variants=tuple(args.variants.split(",")), seed=args.seed
    )
    mover = policy = None
    if not args.analytic:
        from spg.neural.planner_modules import ensure_modules, planner_parts

        mover, policy = planner_parts(ensure_modules(None, log=out.print))
    with tempfile.TemporaryDirectory() as tmp:
        t0 = time.perf_counter()
        write_datasets(Path(tmp), args.seed, ("I",), render=False, progress=False)
        gen = time.perf_counter() - t0
        curve = variants_curve(Path(tmp), config, mover, policy)
    grid = Table(
        "variant",
        *(f"{b:,}" for b in config.budgets),
        title=f"Program accuracy per budget (Dataset I, physics demos, {curve.modules} modules)",
    )
    for v in curve.variants:
        acc = {p.budget: p for p in curve.series(v)}
        grid.add_row(LABELS.get(v, v), *(f"{acc[b].accuracy:.3f}" for b in config.budgets))
    out.print(grid)
    cost = Table(
        "variant",
        *(f"{b:,}" for b in config.budgets),
        title="Wall time (s) / total expansions per curriculum",
    )
    for v in curve.variants:
        acc = {p.budget: p for p in curve.series(v)}
        cost.add_row(
            LABELS.get(v, v), *(f"{acc[b].seconds:.1f} / {acc[b].expansions:,}" for b in config.budgets)
        )
    out.print(cost)
    best = Table(
        "variant", "first budget at best", "accuracy", "paper", "still wrong at best", title="Summary"
    )
    for v, row in zip(curve.variants, summary_rows(curve)):
        first = first_budget_at_best(curve, v)
        wrong = next(p for p in curve.series(v) if p.budget == first).correct
        best.add_row(*row, ", ".join(c for c, ok in wrong if not ok) or "—")
    out.print(best)
    png = plot_curve(curve, args.out)
    if args.json:
        args.json.write_text(json.dumps(curve.to_json(), indent=2))
    out.print(
        f"demonstrations generated in {gen:.1f} s; {len(curve.points)} curricula in {curve.seconds:.1f} s; "
        f"plot: {png}"
    )


if __name__ == "__main__":
    main()
