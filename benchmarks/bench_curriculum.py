"""Benchmark the curriculum: Dataset I demonstrations recorded with physics, 15 concepts from primitives.

Prints the time to generate the demonstrations, each concept's learning time beside the paper's
(about 12 minutes per concept on a GPU server, with GPT-4), and the total.

    .venv/bin/python benchmarks/bench_curriculum.py [--dataset I] [--images]
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

from spg.demos.datasets import write_datasets
from spg.eval.paper_numbers import MINUTES_PER_CONCEPT_GPU
from spg.library.curriculum import run_curriculum


def main() -> None:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dataset", default="I", choices=["I", "II"])
    ap.add_argument("--images", action="store_true", help="also render RGB-D keyframes (slower)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    out = Console(width=140)
    with tempfile.TemporaryDirectory() as tmp:
        root = Path(tmp)
        t0 = time.perf_counter()
        paths = write_datasets(root, args.seed, (args.dataset,), render=args.images, progress=False)
        gen = time.perf_counter() - t0
        report = run_curriculum(root, args.dataset, root / "lib.json")
    table = Table(
        "concept",
        "learned as",
        "ok",
        "score",
        "ours (s)",
        "paper (s)",
        "program (first line)",
        title=f"Curriculum, Dataset {args.dataset}",
    )
    for r in report.records:
        table.add_row(
            r.concept,
            r.learned_as,
            "yes" if r.ok else "NO",
            f"{r.score:.3f}",
            f"{r.seconds:.2f}",
            f"{MINUTES_PER_CONCEPT_GPU * 60:.0f}",
            (r.source.splitlines() or [""])[0],
        )
    out.print(table)
    n = len(report.records)
    out.print(
        f"demonstrations: {len(paths[args.dataset])} generated in {gen:.1f} s (physics"
        f"{', with images' if args.images else ', no images'})"
    )
    out.print(
        f"curriculum: {sum(r.ok for r in report.records)}/{n} learned in {report.seconds:.1f} s "
        f"(paper: about {MINUTES_PER_CONCEPT_GPU * n:.0f} min on a GPU server; ratio "
        f"{MINUTES_PER_CONCEPT_GPU * n * 60 / max(report.seconds, 1e-9):.0f}x)"
    )


if __name__ == "__main__":
    main()
