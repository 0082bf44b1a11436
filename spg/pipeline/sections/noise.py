"""Report section: learning from noisy demonstrations (a small jitter sweep, spg.library.noise_sweep)."""

from __future__ import annotations

import dataclasses
import time
from pathlib import Path
from typing import Callable

from spg.library.noise_sweep import REPORT_SWEEP, format_point, plot_sweep, run_noise_sweep
from spg.pipeline.report import ExtraSection


def noise_section(run_dir: Path, log: Callable[[str], None]) -> ExtraSection | None:
    """Report section: a small jitter sweep (the full one is `benchmarks/bench_noise.py`)."""
    log("noise: program accuracy against box jitter (small sweep)")
    t0 = time.perf_counter()
    points = run_noise_sweep(REPORT_SWEEP)
    image = plot_sweep(points, run_dir / "noise_sweep.png")
    lines = [format_point(p) for p in points]
    text = (
        "Demonstrations of a staircase (sizes 3, 4, 5; tower in the library) with every placed box shifted by up to "
        "the given fraction of a block edge; program accuracy over sizes 1–10 against the paper's "
        "program (a refusal counts 0). With lattice snapping the learner matches each observed box "
        "to its nearest cell. Full sweep: `python benchmarks/bench_noise.py`. "
        f"Measured in {time.perf_counter() - t0:.1f} s.\n\n" + "\n".join(lines)
    )
    return ExtraSection(
        "Learning from noisy demonstrations",
        text,
        images=(("program accuracy against box jitter", image),),
        data=[dataclasses.asdict(p) for p in points],
        preformatted=True,
    )
