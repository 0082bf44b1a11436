"""The report's "Baseline data scaling" section: the stored measurement of benchmarks/bench_baseline.py
(spg.baselines.scaling), plotted into the run folder and tabulated."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from spg.baselines.scaling import RESULTS, load_results, plot_scaling, table_lines
from spg.pipeline.report import ExtraSection


def scaling_section(
    run_dir: Path, log: Callable[[str], None], results: Path = RESULTS
) -> ExtraSection | None:
    """The stored data-scaling measurement as a report section (None when nothing is stored)."""
    data = load_results(results)
    if not data["points"]:
        return None
    log("baseline data-scaling curve (stored measurement of benchmarks/bench_baseline.py)")
    png = plot_scaling(data, run_dir / "baselines" / "scaling.png")
    text = (
        "The neural baseline (SD, SD+G) trained to its stopping rule on N learning demonstrations of "
        "Dataset I's sizes (the 45 of Dataset I, then more generated from the gold programs with "
        "`spg baseline train --train-demos`), scored with physics on the same test tasks as SPG; "
        "'NN' copies the nearest training demonstration (a calibration, not a learner); SPG: the "
        "curriculum learned from the same 45 (3 per concept), its programs executed analytically. Measured by "
        f"`benchmarks/bench_baseline.py` ({data.get('measured', 'date not recorded')}), not in this run."
    )
    return ExtraSection(
        "Baseline data scaling",
        "\n".join([text, "", *table_lines(data)]),
        images=(("IoU against learning demonstrations (Datasets I and III)", png),),
        data=data,
        preformatted=True,
    )
