"""Benchmark the full-size `spg eval --datasets I,III --perception` (positions, choice and placement from
perception), run in chunks of one dataset and size so that a partial run leaves finished parts.

    PYTHONPATH=. python benchmarks/bench_eval_perception.py --library LIB [--neural-dir DIR]
        [--chunks DIR] [--workers 2] [--out spg/perception/results/eval_perception.json]

Each chunk is `spg eval --library LIB --datasets D --sizes N --perception --neural-dir DIR --json`
(Dataset I sizes 3-5, two scenes per size; III sizes 6-10, one: each dataset's defaults; a task's
scene depends on its dataset, concept, size and index only, so the chunks are the full run's
tasks). A chunk whose JSON is already in --chunks is read, not run again. Prints IoU simple /
complex per dataset (task-weighted means over the chunks) and writes them with the chunks done.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path
from typing import Any

from spg.perception.stored_measurements import EVAL

CHUNKS = (("I", 3), ("III", 6), ("I", 4), ("III", 7), ("I", 5), ("III", 8), ("III", 9), ("III", 10))


def run_chunk(dataset: str, size: int, args: argparse.Namespace) -> Path:
    """The chunk's JSON (run now unless it is there)."""
    path = args.chunks / f"chunk_{dataset}_{size}.json"
    if path.is_file():
        return path
    cmd = [
        sys.executable,
        "-c",
        "from spg.cli.main import run; run()",
        "eval",
        "--library",
        str(args.library),
    ]
    cmd += [
        "--datasets",
        dataset,
        "--sizes",
        str(size),
        "--perception",
        "--workers",
        str(args.workers),
        "--json",
    ]
    if args.neural_dir is not None:
        cmd += ["--neural-dir", str(args.neural_dir)]
    out = subprocess.run(
        cmd, check=True, capture_output=True, text=True, env={**os.environ, "OMP_NUM_THREADS": "1"}
    )
    tmp = path.with_suffix(".tmp")
    tmp.write_text(out.stdout)
    tmp.replace(path)
    return path


def summarise(paths: list[Path]) -> dict[str, Any]:
    """Task-weighted IoU per dataset and kind over the chunks' summaries."""
    acc: dict[str, dict[str, list[float]]] = {}
    seconds = 0.0
    for p in paths:
        report = json.loads(p.read_text())["report"]
        seconds += report["seconds"]
        for s in report["summaries"]:
            cell = acc.setdefault(s["dataset"], {}).setdefault(s["kind"], [0.0, 0.0, 0.0])
            n = s["iou"]["n"]
            cell[0] += s["iou"]["mean"] * n
            cell[1] += n
            cell[2] += s["n_missing"]
    return {
        "iou": {
            d: {k: {"mean": v[0] / v[1], "tasks": int(v[1]), "missing": int(v[2])} for k, v in kinds.items()}
            for d, kinds in acc.items()
        },
        "chunks": [p.stem.removeprefix("chunk_") for p in paths],
        "seconds": seconds,
    }


def main() -> None:
    """Run (or read) every chunk and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--library", type=Path, required=True)
    ap.add_argument("--neural-dir", type=Path, default=None)
    ap.add_argument("--chunks", type=Path, default=Path("benchmarks/out/eval_perception"))
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--only-done", action="store_true", help="summarise the chunks already there, run none")
    ap.add_argument("--note", default="", help="stored beside the numbers (what library, which network)")
    ap.add_argument("--out", type=Path, default=EVAL)
    args = ap.parse_args()
    args.chunks.mkdir(parents=True, exist_ok=True)
    paths = []
    for dataset, size in CHUNKS:
        done = args.chunks / f"chunk_{dataset}_{size}.json"
        if args.only_done and not done.is_file():
            continue
        paths.append(run_chunk(dataset, size, args))
    data = summarise(paths)
    data["complete"] = len(paths) == len(CHUNKS)
    data["note"] = args.note
    for d, kinds in data["iou"].items():
        cells = ", ".join(
            f"{k} {v['mean']:.4f} ({v['tasks']} tasks, {v['missing']} missing)" for k, v in kinds.items()
        )
        print(f"Dataset {d} by sight: IoU {cells}")
    print(
        f"chunks {', '.join(data['chunks'])} ({'all' if data['complete'] else 'not all'}); {data['seconds']:.0f} s"
    )
    args.out.parent.mkdir(parents=True, exist_ok=True)
    tmp = args.out.with_suffix(".tmp")
    tmp.write_text(json.dumps(data, indent=1) + "\n")
    tmp.replace(args.out)
    print(f"-> {args.out}")


if __name__ == "__main__":
    main()
