"""The three cost curves side by side in one PNG (matplotlib, Agg canvas: no display needed)."""

from __future__ import annotations

from pathlib import Path

from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from spg.scale.curves import CostCurves


def plot_curves(curves: CostCurves, path: Path) -> Path:
    """Write the curves to `path` (PNG; folders created); returns the path."""
    fig = Figure(figsize=(12, 3.6), dpi=100)
    FigureCanvasAgg(fig)
    a, b, c = fig.subplots(1, 3)
    a.plot([p.workers for p in curves.eval], [p.seconds for p in curves.eval], "o-")
    tasks = curves.eval[0].tasks if curves.eval else 0
    a.set(xlabel="workers", ylabel="seconds", title=f"evaluation ({tasks} tasks, physics)")
    a.set_xticks([p.workers for p in curves.eval])
    a.set_ylim(bottom=0)
    for prune, style in ((True, "o-"), (False, "s--")):
        rows = [p for p in curves.library if p.pruned is prune]
        if rows:
            b.plot(
                [p.concepts for p in rows],
                [p.seconds for p in rows],
                style,
                label="macros pruned" if prune else "every macro offered",
            )
    b.set(xscale="log", xlabel="library concepts", ylabel="seconds", title="learning staircase")
    b.legend()
    c.plot([p.blocks for p in curves.demo_size], [p.seconds for p in curves.demo_size], "o-")
    c.set(xlabel="blocks per demonstration", ylabel="seconds", title="learning row")
    c.set_ylim(bottom=0)
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path)
    return path
