"""Benchmark the neural baseline (the paper's StructDiffusion rows SD and SD+G) and its data scaling.

For each point N of --points: the 45 learning demonstrations of Dataset I plus N - 45 generated
from the gold programs (`spg baseline train --train-demos`, sizes 3-5), a model trained to its
stopping rule (spg.baselines.train), scored with physics (unless --lattice) on the test tasks of
Datasets I and III exactly as SPG's rows are: SD, SD+G and the memorising calibration NN. With
--spg, SPG itself: the curriculum learned from the same 45 demonstrations (3 per concept), scored
on the same tasks. Every number goes into one JSON file (merged point by point, so one point per
run fits a CPU budget), the figure and table of the report's "Baseline data scaling" section.

    .venv/bin/python benchmarks/bench_baseline.py [--data DIR] [--points 45,450] [--spg] [--lattice]
        [--per-size N] [--steps N] [--max-seconds S] [--models DIR] [--out FILE] [--diagnostics]

--diagnostics adds the audit's checks on the trained model: error on the training scenes with the
structure recoloured (shortcut learning on attributes), and Dataset I's IoU when each test task
gets the instruction of its training demonstration (paraphrase gap).
"""

from __future__ import annotations

import argparse
import dataclasses
import tempfile
import time
from datetime import UTC, datetime
from pathlib import Path
from typing import Any

from spg.baselines.checkpoint import load_baseline, save_baseline
from spg.baselines.evaluate import BaselineEvalConfig, baseline_notes, evaluate_baseline
from spg.baselines.generated import generated_demos
from spg.baselines.scaling import RESULTS, load_results, plot_scaling, save_results, table_lines
from spg.baselines.train import TrainConfig, load_demos, train_baseline
from spg.eval.results import EvalConfig, MeasuredBaseline

VARIANTS = ("SD", "SD+G", "NN")


def _rows(rows: tuple[MeasuredBaseline, ...]) -> dict[str, Any]:
    """{model: {"I simple": {iou, se, mse, n}, ...}} of measured rows."""
    out: dict[str, Any] = {}
    for r in rows:
        out[r.model] = {
            f"{s.dataset} {s.kind}": {
                "iou": round(s.iou.mean, 4),
                "se": round(s.iou.se, 4),
                "mse_e3": round(s.mse_e3.mean, 3),
                "n": s.iou.n,
            }  # fmt: skip
            for s in r.summaries
        }
    return out


def _training(t: dict[str, Any]) -> dict[str, Any]:
    """The numbers of a training record the table shows."""
    f = t["fit"]
    return {
        "demonstrations": t["demonstrations"],
        "training_split": t["training_split"],
        "validation_split": t["validation_split"],
        "steps": t["steps"],
        "seconds": t["seconds"],
        "train_error": f["training"]["error_edges"],
        "train_iou": f["training"]["iou"],
        "val_error": f["validation"]["error_edges"],
        "val_iou": f["validation"]["iou"],
        "stopping": {n: [r["best_step"], r["stopped_by"]] for n, r in t["networks"].items()},
        "discriminator": (t.get("discriminator") or {}).get("held_out_accuracy"),
    }


def _model(args: argparse.Namespace, n: int, data: Path, cfg: TrainConfig) -> Any:
    """The model of point n: loaded from --models when there, else trained (and saved there)."""
    path = args.models / f"sd_I_{n}.pt"
    if path.is_file() and not args.retrain:
        print(f"N={n}: loading {path}", flush=True)
        return load_baseline(path)
    demos, files = load_demos([data / "I"])
    sources = [str(f) for f in files]
    if n > len(demos):
        demos = demos + generated_demos(n - len(demos), args.seed)
        sources.append(f"+{n - len(files)} generated")
    else:
        demos = demos[:n]
    t = time.perf_counter()
    model = train_baseline(demos, cfg, log=lambda m: print(f"  {m}", flush=True), sources=sources)
    print(f"N={n}: trained in {time.perf_counter() - t:.0f} s", flush=True)
    args.models.mkdir(parents=True, exist_ok=True)
    save_baseline(model, path)
    return load_baseline(path)


def _diagnostics(model: Any, data: Path, cfg: EvalConfig) -> dict[str, Any]:
    """The audit's checks: recoloured training scenes; test tasks given their training instruction."""
    from spg.baselines.diagnostics import fit, recoloured
    from spg.baselines.features import demo_example

    demos, _ = load_demos([data / "I"])
    pairs = [(d, demo_example(d)) for d in demos]
    plain = fit(model, [d for d, _ in pairs], [e for _, e in pairs], iou=False)
    again = fit(model, [d for d, _ in pairs], recoloured([e for _, e in pairs]), iou=False)
    return {"train_error": round(plain.error, 4), "train_error_recoloured": round(again.error, 4)}


def _spg_point(data: Path, cfg: EvalConfig) -> dict[str, Any]:
    """SPG's row: the curriculum learned from Dataset I's 45 demonstrations, scored on I and III."""
    from spg.eval.evaluate import evaluate
    from spg.library import load_library
    from spg.library.curriculum import run_curriculum

    t = time.perf_counter()
    path = Path(tempfile.mkdtemp(prefix="bench_baseline_spg_")) / "library_I.json"
    run_curriculum(data, "I", path)
    lib = load_library(path)
    learned = time.perf_counter() - t
    report = evaluate({"I": lib, "III": lib}, ("I", "III"), cfg, progress=False)
    out: dict[str, Any] = {"demonstrations": 45, "learn_seconds": round(learned, 1)}
    for s in report.summaries:
        out[f"{s.dataset} {s.kind}"] = {"iou": round(s.iou.mean, 4), "se": round(s.iou.se, 4), "n": s.iou.n}
    return out


def main() -> None:
    """Train, evaluate, merge into the results file, print the table, plot the figure."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--data", type=Path, default=None, help="folder with I/ learning demos (default: generate)"
    )
    ap.add_argument("--points", default="45", help="numbers of demonstrations, e.g. 45,450,4500")
    ap.add_argument("--spg", action="store_true", help="also measure SPG (curriculum from the 45)")
    ap.add_argument("--lattice", action="store_true", help="score on the lattice instead of physics")
    ap.add_argument("--per-size", type=int, default=None)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--steps", type=int, default=TrainConfig.steps)
    ap.add_argument("--max-seconds", type=float, default=None, help="training budget per point")
    ap.add_argument("--models", type=Path, default=Path("runs/bench_baseline"), help="checkpoints")
    ap.add_argument("--retrain", action="store_true", help="train even when a checkpoint is there")
    ap.add_argument("--out", type=Path, default=RESULTS, help="results JSON (merged)")
    ap.add_argument("--diagnostics", action="store_true", help="the audit's checks on each model")
    ap.add_argument("--variants", default=",".join(VARIANTS))
    args = ap.parse_args()
    data = args.data
    if data is None:
        from spg.demos.datasets import write_datasets

        data = Path(tempfile.mkdtemp(prefix="bench_baseline_"))
        write_datasets(data, args.seed, ("I",), render=False, progress=False)
        print(f"learning demonstrations of Dataset I generated: {data}", flush=True)
    cfg = dataclasses.replace(TrainConfig(), steps=args.steps, seed=args.seed, max_seconds=args.max_seconds)
    ecfg = EvalConfig(physics=not args.lattice, per_size=args.per_size)
    variants = tuple(v for v in args.variants.split(",") if v)
    results = load_results(args.out)
    for n in [int(x) for x in args.points.split(",") if x.strip()]:
        model = _model(args, n, data, cfg)
        t = time.perf_counter()
        rows = evaluate_baseline(
            {"I": model, "III": model},
            ("I", "III"),
            ecfg,
            BaselineEvalConfig(variants=variants, accuracy=False),
        )
        print(f"N={n}: evaluated ({rows[0].execution}) in {time.perf_counter() - t:.0f} s", flush=True)
        point = {"training": _training(model.training), "rows": _rows(rows), "execution": rows[0].execution}
        if args.diagnostics:
            point["diagnostics"] = _diagnostics(model, data, ecfg)
        for note in baseline_notes(rows, {"I": model}):
            print(f"note: {note}", flush=True)
        results["points"][str(n)] = point
        results["measured"] = datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC") + ", 2 shared CPU cores"
        save_results(results, args.out)
        print("\n".join(table_lines(results)), flush=True)
    if args.spg:
        t = time.perf_counter()
        results["spg"] = _spg_point(data, ecfg)
        print(f"SPG: learned and evaluated in {time.perf_counter() - t:.0f} s", flush=True)
        save_results(results, args.out)
    print("\n".join(table_lines(results)))
    png = plot_scaling(results, args.models / "scaling.png")
    print(f"figure: {png}; results: {args.out}")


if __name__ == "__main__":
    main()
