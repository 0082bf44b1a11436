"""Report section: program accuracy against the expansion budget per MCTS variant (spg.eval.mcts_variants)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Callable

from spg.demos.datasets import write_datasets
from spg.eval.mcts_variants import VariantsConfig, plot_curve, summary_text, variants_curve
from spg.neural.planner_modules import ensure_modules, planner_parts
from spg.parallel import ParallelConfig
from spg.pipeline.report import ExtraSection

Log = Callable[[str], None]


def mcts_variants_section(
    config: VariantsConfig = VariantsConfig(),
    neural_dir: Path | None = None,
    analytic: bool = False,
    parallel: ParallelConfig = ParallelConfig(),
) -> Callable[[Path, Log], ExtraSection]:
    """A main-job section maker: curve on run_dir/data, plot and JSON into run_dir."""

    def make_section(run_dir: Path, log: Log) -> ExtraSection:
        """Run the curve on the main job's Dataset demos and return the report section."""

        data = Path(run_dir) / "data"
        if not (data / config.dataset).is_dir():
            log(
                f"MCTS variants: no Dataset {config.dataset} under {data}; generating it (physics, no images)"
            )
            write_datasets(data, config.seed, (config.dataset,), render=False, progress=False)
        mover = policy = None
        if not analytic:
            mover, policy = planner_parts(ensure_modules(neural_dir, log=log))
        log("MCTS variants: learning the curriculum per variant and expansion budget")
        curve = variants_curve(data, config, mover, policy, parallel=parallel)
        png = plot_curve(curve, Path(run_dir) / "mcts_variants.png")
        blob = curve.to_json()
        (Path(run_dir) / "mcts_variants.json").write_text(json.dumps(blob, indent=2))
        return ExtraSection(
            "MCTS variants",
            summary_text(curve, config.caps),
            images=(("Program accuracy vs expansion budget (paper's points hollow)", png),),
            data=blob,
            preformatted=True,
        )

    return make_section
