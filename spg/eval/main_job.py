"""The main job (`spg demo`): data -> curriculum I and II -> evaluation -> pictures -> report."""

from __future__ import annotations

import dataclasses
import json
import time
from dataclasses import dataclass, field
from datetime import datetime
from pathlib import Path
from typing import Callable

from spg.concepts import CURRICULUM
from spg.demos.datasets import write_datasets
from spg.eval.evaluate import evaluate
from spg.eval.pictures import concept_pictures
from spg.eval.report import ExtraSection, write_report
from spg.eval.results import EvalConfig, EvalReport, MeasuredBaseline
from spg.eval.tables import paper_tables, tables_json
from spg.library.curriculum import ConceptRecord, CurriculumConfig, CurriculumReport, run_curriculum
from spg.library.store import load_library
from spg.neural.provide import ensure_modules, planner_parts
from spg.parallel import ParallelConfig, default_workers, imported_spg_modules, warm_up

Log = Callable[[str], None]


@dataclass(frozen=True)
class DemoConfig:
    """What the main job runs; defaults reproduce the paper's setting on this machine."""

    seed: int = 0
    images: bool = True
    physics_eval: bool = True
    curriculum: CurriculumConfig = field(default_factory=CurriculumConfig)
    picture_sizes: tuple[int, int] = (4, 8)
    neural: bool = True
    neural_dir: Path | None = None
    extra_sections: tuple[Callable[[Path, Log], ExtraSection | None], ...] = ()
    parallel: ParallelConfig = field(default_factory=lambda: ParallelConfig(workers=default_workers()))
    # measured baseline rows for Tables 1-4 (and report notes), from the run folder's data
    baselines: Callable[[Path, Log], tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]] | None = None


def new_run_dir(root: Path = Path("runs")) -> Path:
    """runs/<timestamp>/ (a suffix keeps two runs in the same second apart)."""
    stamp = datetime.now().strftime("%Y%m%d-%H%M%S")
    run = root / stamp
    k = 1
    while run.exists():
        run = root / f"{stamp}-{k}"
        k += 1
    run.mkdir(parents=True)
    return run


def run_main_job(
    run_dir: Path,
    config: DemoConfig = DemoConfig(),
    log: Log = print,
    on_step: Callable[[ConceptRecord, int, int], None] | None = None,
) -> Path:
    """Run everything end to end into run_dir; return the report's path."""

    timings: dict[str, float] = {}
    extras: list[ExtraSection] = []
    curriculum = config.curriculum
    if config.parallel.workers > 1 and config.parallel.backend == "processes":
        # The fork server imports torch, PyBullet and spg while the neural modules load; every
        # pool below (data, evaluations, sweeps) then forks its workers from it in milliseconds.
        warm_up(imported_spg_modules())
    if config.neural:
        t = time.perf_counter()
        curriculum, neural_section = _with_neural(curriculum, config.neural_dir, log)
        extras.append(neural_section)
        timings["neural modules (load, or pre-train when missing), s"] = time.perf_counter() - t
    data = run_dir / "data"
    t = time.perf_counter()
    log("generating the learning demonstrations of Datasets I and II (physics, settled keyframes)")
    write_datasets(data, config.seed, ("I", "II"), render=config.images, parallel=config.parallel)
    timings["data generation (Datasets I and II learning demos), s"] = time.perf_counter() - t

    reports: dict[str, CurriculumReport] = {}
    libs = {}
    for ds in ("I", "II"):
        t = time.perf_counter()
        log(f"learning the curriculum of Dataset {ds} from primitives only")
        path = run_dir / f"library_{ds}.json"
        reports[ds] = run_curriculum(data, ds, path, curriculum, on_step)
        timings[f"curriculum Dataset {ds} (15 concepts), s"] = time.perf_counter() - t
        libs[ds] = load_library(path)
    libs["III"] = libs["I"]

    t = time.perf_counter()
    log("evaluating on the test tasks of Datasets I, II, III")
    report = evaluate(
        libs,
        ("I", "II", "III"),
        EvalConfig(physics=config.physics_eval, fast_path=False),
        parallel=config.parallel,
    )
    timings["evaluation (I, II, III), s"] = time.perf_counter() - t
    if config.baselines is not None:
        import dataclasses

        t = time.perf_counter()
        rows, notes = config.baselines(run_dir, log)
        report = dataclasses.replace(report, baselines=rows, notes=(*report.notes, *notes))
        timings["baselines SD, SD+G (train small models, evaluate), s"] = time.perf_counter() - t
    if config.neural:
        t = time.perf_counter()
        log("evaluating again, the learned programs executing with the neural move_head")
        neural_report = evaluate(
            libs,
            ("I", "II", "III"),
            EvalConfig(physics=config.physics_eval, fast_path=False, neural_execution=True),
            parallel=config.parallel,
        )
        timings["evaluation with neural move_head execution (I, II, III), s"] = time.perf_counter() - t
        extras.append(_tables_section(neural_report))

    t = time.perf_counter()
    log("rendering each learned concept at an in-distribution and an out-of-distribution size")
    names = [n for n in CURRICULUM if n in libs["I"].names]
    pictures = concept_pictures(libs["I"].concepts(), names, run_dir / "pictures", sizes=config.picture_sizes)
    timings["pictures, s"] = time.perf_counter() - t

    for make in config.extra_sections:
        section = make(run_dir, log)
        if section is not None:
            extras.append(section)
    records = [r for ds in ("I", "II") for r in reports[ds].records]
    return write_report(
        run_dir,
        eval_report=report,
        library={"I": libs["I"], "II": libs["II"]},
        curriculum_records=records,
        timings=timings,
        pictures=pictures,
        extra_sections=extras,
    )


def _with_neural(
    curriculum: CurriculumConfig, directory: Path | None, log: Log
) -> tuple[CurriculumConfig, ExtraSection]:
    """The curriculum config with the neural move_head and pi_neural, and a report section on them."""

    log("loading the neural modules (pre-training them if no checkpoint exists)")
    modules = ensure_modules(directory, log=log)
    mover, policy = planner_parts(modules)
    plan = dataclasses.replace(curriculum.learn.plan, head_mover=mover, policy=policy)
    learn = dataclasses.replace(curriculum.learn, plan=plan)
    lines = [
        "Pre-trained on the twin-towers corpus; held-out numbers against the analytic ground truth.",
        "The curriculum searched its plans with this neural move_head and pi_neural pruning.",
        "",
    ]
    for module, metrics in modules.metrics.items():
        nums = ", ".join(f"{k} {v:.3f}" if isinstance(v, float) else f"{k} {v}" for k, v in metrics.items())
        lines.append(f"{module}: {nums}")
    section = ExtraSection(
        "Neural modules", "\n".join(lines), data=json.loads(json.dumps(modules.metrics)), preformatted=True
    )
    return dataclasses.replace(curriculum, learn=learn), section


def _tables_section(report: EvalReport) -> ExtraSection:
    """The paper's tables for an evaluation in which learned programs ran with the neural move_head."""
    text = (
        "The same test tasks, with every learned program executed through the pre-trained neural "
        "move_head (the paper's inference setting; gold programs stay analytic). Its small errors in "
        "head position make the IoU fall below 1."
    )
    return ExtraSection(
        "Evaluation with the neural move_head at execution",
        text,
        data=tables_json(report),
        tables=tuple(paper_tables(report)),
    )
