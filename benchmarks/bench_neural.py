"""Benchmark: full pre-training of the neural modules (default config) — time and held-out accuracy.

    .venv/bin/python benchmarks/bench_neural.py [--out DIR] [--demos N] [--sim-sample K] [--json]

`--sim-sample K` also times recording K demonstrations through PyBullet (source="sim") and
extrapolates to the corpus size, to compare with the lattice source used by default.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from spg.neural.corpus import CorpusConfig, build_corpus  # noqa: E402
from spg.neural.train import PretrainConfig, PretrainReport, pretrain  # noqa: E402


def _sim_seconds_per_demo(sample: int) -> float:
    """Seconds per demonstration recorded through the simulator."""
    t0 = time.perf_counter()
    build_corpus(CorpusConfig(n_demos=sample, source="sim"))
    return (time.perf_counter() - t0) / sample


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print the report."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, default=None, help="checkpoint directory (default: a temp dir)")
    ap.add_argument("--demos", type=int, default=CorpusConfig().n_demos)
    ap.add_argument("--sim-sample", type=int, default=0)
    ap.add_argument("--json", action="store_true", help="print the report as JSON")
    args = ap.parse_args(argv)
    config = PretrainConfig(corpus=CorpusConfig(n_demos=args.demos))
    with tempfile.TemporaryDirectory() as tmp:
        out = args.out or Path(tmp) / "neural"
        t0 = time.perf_counter()
        report: PretrainReport = pretrain(out, config, progress=not args.json)
        wall = time.perf_counter() - t0
    result = {"wall_seconds": round(wall, 1), "report": dataclasses.asdict(report)}
    if args.sim_sample:
        per = _sim_seconds_per_demo(args.sim_sample)
        result["sim_corpus_seconds_per_demo"] = per
        result["sim_corpus_extrapolated_seconds"] = per * args.demos
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(
            f"pretrain wall time: {wall:.1f} s  ("
            + ", ".join(f"{k} {v:.1f} s" for k, v in report.seconds)
            + ")"
        )
        if args.sim_sample:
            print(
                f"corpus via PyBullet: {result['sim_corpus_seconds_per_demo'] * 1e3:.0f} ms/demo -> "
                f"~{result['sim_corpus_extrapolated_seconds']:.0f} s for {args.demos} demos "
                f"(lattice: {dict(report.seconds)['corpus']:.1f} s)"
            )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
