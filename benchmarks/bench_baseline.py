"""Benchmark the neural baseline (the paper's StructDiffusion rows SD and SD+G), full size.

Generates the learning demonstrations of Datasets I and II (PyBullet, no images) unless --data
is given, trains the full model on each (3000 steps per network, width 64, 50 diffusion steps),
scores SD and SD+G on the test tasks of Datasets I, II, III (physics unless --lattice), and
prints the measured rows beside the paper's reported ones, with training time and data size.

    .venv/bin/python benchmarks/bench_baseline.py [--data DIR] [--steps N] [--lattice] [--per-size N]
        [--variants SD,SD+G,SD+G(analytic)] [--discriminator-steps N] [--datasets I,II,III]

SD+G ranks its samples with the learned discriminator; SD+G(analytic) with the analytic
support/overlap check (the comparison of the two).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

from spg.baselines.evaluate import BaselineEvalConfig, baseline_notes, evaluate_baseline
from spg.baselines.registry import VARIANTS
from spg.baselines.train import TrainConfig, load_demos, train_baseline
from spg.eval import paper_numbers as paper
from spg.eval.results import EvalConfig


def main() -> None:
    """Train, evaluate, print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--data", type=Path, default=None, help="folder with I/ and II/ learning demos")
    ap.add_argument("--steps", type=int, default=TrainConfig.steps)
    ap.add_argument("--lattice", action="store_true", help="score on the lattice instead of physics")
    ap.add_argument("--per-size", type=int, default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument(
        "--variants",
        default=",".join(VARIANTS),
        help=f"variants to score (default all: {', '.join(VARIANTS)}; the report's rows: SD, SD+G)",
    )
    ap.add_argument("--discriminator-steps", type=int, default=TrainConfig.discriminator_steps)
    ap.add_argument("--datasets", default="I,II,III", help="datasets to score (III uses the model of I)")
    ap.add_argument("--no-accuracy", action="store_true", help="skip the structure-accuracy columns (faster)")
    args = ap.parse_args()
    variants = tuple(v.strip() for v in args.variants.split(",") if v.strip())
    unknown = [v for v in variants if v not in VARIANTS]
    if unknown:
        ap.error(f"--variants: unknown {', '.join(unknown)} (choose {', '.join(VARIANTS)})")
    datasets = tuple(d.strip().upper() for d in args.datasets.split(",") if d.strip())
    console = Console(width=200)  # the table is wide: never truncate its numbers
    data = args.data
    if data is None:
        from spg.demos.datasets import write_datasets

        data = Path(tempfile.mkdtemp(prefix="bench_baseline_"))
        t = time.perf_counter()
        write_datasets(data, args.seed, ("I", "II"), render=False, progress=False)
        console.print(
            f"learning demonstrations of I and II generated in {time.perf_counter() - t:.1f} s: {data}"
        )
    cfg = dataclasses.replace(
        TrainConfig(), steps=args.steps, seed=args.seed, discriminator_steps=args.discriminator_steps
    )
    models = {}
    for ds in sorted({"I" if d == "III" else d for d in datasets}):
        demos, files = load_demos([data / ds])
        models[ds] = train_baseline(demos, cfg, sources=[str(f) for f in files])
        t = models[ds].training
        console.print(
            f"Dataset {ds}: trained on {t['demonstrations']} demonstrations, {t['examples_seen']} examples "
            f"seen, {t['seconds']:.1f} s, final losses {t['final_loss']}"
        )
    if "I" in models:
        models["III"] = models["I"]
    t0 = time.perf_counter()
    rows = evaluate_baseline(
        models,
        datasets,
        EvalConfig(physics=not args.lattice, per_size=args.per_size),
        BaselineEvalConfig(variants=variants, early_exit=False, accuracy=not args.no_accuracy),
    )
    console.print(f"evaluation ({rows[0].execution}): {time.perf_counter() - t0:.1f} s")
    out = Table(title="Neural baseline, measured beside the paper's rows")
    for col in (
        "model",
        "source",
        "I simple IoU",
        "I complex IoU",
        "I simple MSE",
        "I complex MSE",
        "III simple IoU",
        "III complex IoU",
        "R.D.% s / c",
        "II simple IoU",
        "II complex IoU",
        "struct. acc. I s/c",
    ):
        out.add_column(col, justify="right")
    for r in rows:
        s = {(x.dataset, x.kind): x for x in r.summaries}

        def cell(ds: str, what: str, s: dict = s) -> list[str]:
            """The simple and complex cells of one dataset ('—' when not scored)."""
            out_cells = []
            for k in ("simple", "complex"):
                x = s.get((ds, k))
                if x is None:
                    out_cells.append("—")
                elif what == "accuracy":
                    out_cells.append("—" if x.accuracy is None else f"{x.accuracy:.2f}")
                else:
                    out_cells.append(f"{getattr(x, what).mean:.2f}")
            return out_cells

        rd = [
            r.relative_decrease(k) if ("III", k) in s and ("I", k) in s else None
            for k in ("simple", "complex")
        ]
        out.add_row(
            f"{r.model} (measured)",
            "measured",
            *cell("I", "iou"),
            *cell("I", "mse_e3"),
            *cell("III", "iou"),
            " / ".join("—" if v is None else f"{v:.1f}" for v in rd),
            *cell("II", "iou"),
            " / ".join(cell("I", "accuracy")),
        )
        if r.model not in paper.IN_DISTRIBUTION:
            continue
        (a, b), (c, d) = paper.IN_DISTRIBUTION[r.model], paper.OUT_OF_DISTRIBUTION[r.model]
        out.add_row(
            f"{r.model} (paper)",
            "reported",
            f"{a[0]:.2f}",
            f"{b[0]:.2f}",
            f"{a[2]:.2f}",
            f"{b[2]:.2f}",
            f"{c[0]:.2f}",
            f"{d[0]:.2f}",
            f"{c[1]:.1f} / {d[1]:.1f}",
            "—",
            "—",
            "NA",
        )
    console.print(out)
    for note in baseline_notes(rows, models):
        console.print(f"[dim]note: {note}[/]")


if __name__ == "__main__":
    main()
