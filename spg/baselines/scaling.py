"""The data-scaling measurement of the neural baseline: IoU on Datasets I and III against the number
of learning demonstrations, for SD and SD+G, beside SPG's 3 demonstrations per concept.

`benchmarks/bench_baseline.py` measures it (one point per run, merged into one JSON file);
spg.pipeline.sections.baseline_scaling puts the stored measurement in the report (a figure and a
table, marked as measured by the benchmark, with its date), since training thousands of
demonstrations does not fit in `make demo`'s minutes. The stored file:
spg/baselines/results/scaling.json.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from spg.core.files import atomic_target

RESULTS = Path(__file__).parent / "results" / "scaling.json"
CELLS: tuple[tuple[str, str], ...] = (
    ("I", "simple"),
    ("I", "complex"),
    ("III", "simple"),
    ("III", "complex"),
)


def load_results(path: Path = RESULTS) -> dict[str, Any]:
    """The stored measurement ({"points": {N: {...}}, "spg": {...}}), or an empty one."""
    if not path.is_file():
        return {"points": {}, "spg": None}
    data = json.loads(path.read_text())
    data.setdefault("points", {})
    data.setdefault("spg", None)
    return data


def save_results(data: dict[str, Any], path: Path = RESULTS) -> Path:
    """Write the measurement atomically (sorted keys: stable diffs)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    with atomic_target(path) as tmp:
        Path(tmp).write_text(json.dumps(data, indent=1, sort_keys=True) + "\n")
    return path


def _iou(row: dict[str, Any] | None, ds: str, kind: str) -> float:
    """A row's IoU mean of one dataset and kind (nan when absent)."""
    if not row:
        return math.nan
    v = row.get(f"{ds} {kind}")
    return float(v["iou"]) if isinstance(v, dict) and v.get("iou") is not None else math.nan


def table_lines(data: dict[str, Any]) -> list[str]:
    """Plain-text table: one line per (N, model), IoU simple / complex on I and III, training fit."""
    out = [
        "demos  model   I simple  I complex  III simple  III complex  train err (edges)  val err  "
        "train IoU  steps  seconds"
    ]
    for n in sorted(data["points"], key=int):
        p = data["points"][n]
        t = p.get("training", {})
        for model in ("SD", "SD+G", "NN"):
            row = p.get("rows", {}).get(model)
            if row is None:
                continue
            cells = "  ".join(f"{_iou(row, ds, k):9.3f}" for ds, k in CELLS)
            fit = (
                f"{t.get('train_error', math.nan):17.3f}  {t.get('val_error', math.nan):7.3f}  "
                f"{t.get('train_iou', math.nan):9.3f}  {t.get('steps', 0):5d}  {t.get('seconds', 0):7.0f}"
                if model != "NN"
                else ""
            )
            out.append(f"{int(n):5d}  {model:6s} {cells}  {fit}")
    spg = data.get("spg")
    if spg:
        cells = "  ".join(f"{_iou(spg, ds, k):9.3f}" for ds, k in CELLS)
        out.append(f"{spg.get('demonstrations', 45):5d}  SPG    {cells}  (3 demonstrations per concept)")
    return out


def plot_scaling(data: dict[str, Any], png: Path) -> Path:
    """IoU against demonstrations (log x), one panel per (dataset, kind); SD, SD+G, NN lines, SPG a star."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    ns = sorted(data["points"], key=int)
    fig, axes = plt.subplots(1, 4, figsize=(14, 3.7), sharey=True)
    for ax, (ds, kind) in zip(axes, CELLS):
        for model, style in (("SD", "o-"), ("SD+G", "s-"), ("NN", "x--")):
            xs = [int(n) for n in ns if model in data["points"][n].get("rows", {})]
            ys = [_iou(data["points"][str(n)]["rows"][model], ds, kind) for n in xs]
            if xs:
                ax.plot(xs, ys, style, label=model if model != "NN" else "nearest demo (calibration)")
        spg = data.get("spg")
        if spg:
            ax.plot(
                [spg.get("demonstrations", 45)],
                [_iou(spg, ds, kind)],
                "*",
                ms=14,
                label="SPG (3 per concept)",
            )
        ax.set_xscale("log")
        ticks = sorted({int(n) for n in ns} | ({int(spg.get("demonstrations", 45))} if spg else set()))
        ax.set_xticks(ticks, [str(t) for t in ticks])
        ax.minorticks_off()
        ax.set_xlim(min(ticks) / 1.5, max(ticks) * 1.5)
        ax.set_title(f"Dataset {ds}, {kind}")
        ax.set_xlabel("learning demonstrations")
        ax.set_ylim(0, 1.02)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("IoU (physics)")
    handles, labels = axes[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8)
    fig.tight_layout(rect=(0, 0.08, 1, 1))
    png.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(png, dpi=90)
    plt.close(fig)
    return png
