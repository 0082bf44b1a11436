"""Benchmark the closed loop of `--perception`: the agent acting on what its camera sees.

    PYTHONPATH=. python benchmarks/bench_closed_loop.py [--neural-dir DIR] [--robots teleport,panda]
        [--nudge-seeds 5] [--out DIR] [--store]

Prints, per run of the paper's three constrained instructions (paper §5, Q4) and its two
goal-planning scenes, followed by sight (blocks from depth, words from pixels, every move by
what lies at a perceived position): whether every check held on the simulator's final scene and
on the last image; then towers with a block knocked off mid-build: noticed, put back, all checks.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import torch

from spg.concepts import paper_concepts
from spg.neural.planner_modules import default_dir
from spg.perception.grounding_train import ensure_grounder
from spg.perception.stored_measurements import LOOP
from spg.pipeline.closed_loop import nudge_experiment, paper_runs


def main() -> None:
    """Run and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--neural-dir", type=Path, default=None)
    ap.add_argument("--robots", default="teleport,panda")
    ap.add_argument("--nudge-seeds", type=int, default=5)
    ap.add_argument("--out", type=Path, default=Path("benchmarks/out/closed_loop"))
    ap.add_argument(
        "--store", action="store_true", help=f"also write the runs to {LOOP} (the report's stored rows)"
    )
    args = ap.parse_args()
    torch.set_num_threads(1)
    directory = args.neural_dir or default_dir()
    grounder = ensure_grounder(directory)
    concepts = paper_concepts()
    args.out.mkdir(parents=True, exist_ok=True)
    t = time.perf_counter()
    runs = paper_runs(concepts, grounder, tuple(args.robots.split(",")), neural_dir=directory)
    print("== the paper's instructions and goal scenes, by sight ==")
    for r in runs:
        print(
            f"  {r.robot:8s} {r.name:24s} {'ok' if r.ok else 'FAILED':6s} checks on the truth {r.checks_true}/"
            f"{r.checks}, on the last image {r.checks_seen}/{r.checks}; {r.moves} moves, {r.repairs} repairs"
            + (f"  ({r.error[:120]})" if r.error else "")
        )
    print(f"  [{time.perf_counter() - t:.0f} s]")
    t = time.perf_counter()
    nudge = nudge_experiment(concepts, grounder, args.out, range(args.nudge_seeds), log=print)
    print(
        f"== knocked off mid-build: {nudge.runs} towers of 4, noticed {nudge.noticed}, put back {nudge.repaired}, "
        f"all checks on the truth {nudge.ok}; figure {nudge.figure}  [{time.perf_counter() - t:.0f} s]"
    )
    data = {"runs": [r.to_json() for r in runs], "nudge": nudge.to_json()}
    (args.out / "results.json").write_text(json.dumps(data, indent=1))
    print(f"results: {args.out / 'results.json'}")
    if args.store:
        # the figure lives in --out, a scratch folder: the stored copy names it relative to that folder
        stored = {**data, "nudge": {**data["nudge"], "figure": Path(str(nudge.figure)).name}}
        LOOP.parent.mkdir(parents=True, exist_ok=True)
        tmp = LOOP.with_suffix(".tmp")
        tmp.write_text(json.dumps(stored, indent=1) + "\n")
        tmp.replace(LOOP)
        print(f"stored: {LOOP}")


if __name__ == "__main__":
    main()
