"""Benchmark learning from noisy demonstrations: program accuracy against box jitter 0-40 %.

Two sweeps, each with lattice snapping on and off (`LearnConfig.snap`):
- uniform: exact lattice demonstrations, every placed box shifted by up to the level (of its
  size; depth: of the block edge), concepts tower, staircase, pyramid, boundary;
- physics: demonstrations recorded in PyBullet with `--noise jitter=LEVEL` (Gaussian sides),
  tower and staircase, one seed.
A refused concept counts 0 (a refusal is never a wrong program stored).

    .venv/bin/python benchmarks/bench_noise.py [--quick] [--out noise.png]
"""

from __future__ import annotations

import argparse
import dataclasses
import time
from pathlib import Path

from spg.library.noise_sweep import NoiseSweepConfig, plot_sweep, run_noise_sweep


def main() -> None:
    """Run both sweeps and print one line per (level, snapping)."""
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--quick", action="store_true", help="Fewer levels and concepts.")
    ap.add_argument("--out", type=Path, default=None, help="Save the uniform sweep's plot here.")
    args = ap.parse_args()
    uniform = NoiseSweepConfig()
    physics = NoiseSweepConfig(
        levels=(0.0, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4),
        concepts=("tower", "staircase"),
        seeds=(0,),
        kind="physics",
    )
    if args.quick:
        uniform = dataclasses.replace(
            uniform, levels=(0.0, 0.2, 0.4), concepts=("tower", "staircase"), seeds=(0,)
        )
        physics = dataclasses.replace(physics, levels=(0.1, 0.25), concepts=("staircase",))
    for label, cfg in (("uniform jitter (bound)", uniform), ("physics demos, Gaussian jitter", physics)):
        print(f"--- {label}: concepts {', '.join(cfg.concepts)}, seeds {cfg.seeds}", flush=True)
        t0 = time.perf_counter()
        points = run_noise_sweep(cfg, log=lambda line: print(line, flush=True))
        print(f"    {time.perf_counter() - t0:.1f} s")
        if args.out is not None and cfg.kind == "uniform":
            print(f"    plot: {plot_sweep(points, args.out)}")


if __name__ == "__main__":
    main()
