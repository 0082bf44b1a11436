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
from spg.eval.evaluate import evaluate_settings
from spg.eval.pictures import concept_pictures
from spg.eval.report import ExtraSection, write_report
from spg.eval.results import EvalConfig, EvalReport, MeasuredBaseline
from spg.eval.tables import paper_tables, tables_json
from spg.library.curriculum import ConceptRecord, CurriculumConfig, CurriculumReport, run_curriculum
from spg.library.store import load_library
from spg.neural.checkpoints import FILES as CHECKPOINT_FILES
from spg.neural.provide import default_dir, ensure_modules, planner_parts
from spg.parallel import ParallelConfig, default_workers, in_background, run_all, warm_up

Log = Callable[[str], None]
Section = Callable[[Path, Log], ExtraSection | None]
Baselines = Callable[[Path, Log], tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]]]
# The modules of the demo's process pools' tasks (data, evaluation, sweep, corpus), imported once in
# the fork server its workers are forked from.
POOL_MODULES = (
    "spg.eval.main_job",
    "spg.demos.datasets",
    "spg.eval.evaluate",
    "spg.eval.mcts_variants",
    "spg.neural.checkpoints",  # torch, for the neural move_head the workers load
)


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
    extra_sections: tuple[Section, ...] = ()
    parallel: ParallelConfig = field(default_factory=lambda: ParallelConfig(workers=default_workers()))
    # measured baseline rows for Tables 1-4 (and report notes), from the run folder's data only
    baselines: Baselines | None = None
    # Those of extra_sections that read neither the neural modules nor the learned libraries (only
    # the run folder and their own scenes): while the neural modules pre-train on one core, they
    # and the baselines run on the other, after the learning demonstrations (picklable makers).
    alongside: tuple[Section, ...] = ()

    def __post_init__(self) -> None:
        stray = [getattr(m, "__name__", repr(m)) for m in self.alongside if m not in self.extra_sections]
        if stray:
            raise ValueError(f"alongside sections must also be in extra_sections: {', '.join(stray)}")


@dataclass(frozen=True)
class LearningData:
    """The learning demonstrations of Datasets I and II to write (picklable, for a worker).

    out_dir: the run's data folder. seed: the base seed. images: render RGB-D keyframes.
    parallel: where the (dataset, concept) jobs run.
    """

    out_dir: Path
    seed: int
    images: bool
    parallel: ParallelConfig
    progress: bool = True


def write_learning_data(job: LearningData) -> None:
    """Write Datasets I and II's learning demonstrations (physics, settled keyframes)."""
    write_datasets(
        job.out_dir, job.seed, ("I", "II"), render=job.images, parallel=job.parallel, progress=job.progress
    )


@dataclass(frozen=True)
class AlongsideJob:
    """What a second process runs while the neural modules pre-train (picklable).

    data: the learning demonstrations to write first (None: already there). run_dir: the run
    folder the baselines and sections read and write. baselines / sections: as in DemoConfig.
    stop_file: once this file exists, nothing new is started (the main process makes it when
    pre-training ends and does what is left itself, so neither waits long for the other).
    """

    data: LearningData | None
    run_dir: Path
    baselines: Baselines | None
    sections: tuple[Section, ...]
    stop_file: Path | None = None


@dataclass(frozen=True)
class AlongsideResult:
    """What the second process made: baseline rows and notes (None: not started), the sections it
    made (the first ones of the job's, in order), step times in seconds, and the messages it
    logged (printed by the main process when it collects them)."""

    baselines: tuple[tuple[MeasuredBaseline, ...], tuple[str, ...]] | None
    sections: tuple[ExtraSection | None, ...]
    seconds: tuple[tuple[str, float], ...]
    log: tuple[str, ...]


def run_alongside(job: AlongsideJob) -> AlongsideResult:
    """The data, then the baselines, then each section, one after another in this process, until
    the stop file appears (the data are always written)."""
    lines: list[str] = []
    seconds: list[tuple[str, float]] = []

    def stopped() -> bool:
        return job.stop_file is not None and job.stop_file.exists()

    t = time.perf_counter()
    if job.data is not None:
        write_learning_data(job.data)
        seconds.append(("data generation (Datasets I and II learning demos)", time.perf_counter() - t))
    rows = None
    if job.baselines is not None and not stopped():
        t = time.perf_counter()
        rows = job.baselines(job.run_dir, lines.append)
        seconds.append(("baselines SD, SD+G (train small models, evaluate)", time.perf_counter() - t))
    sections = []
    for make in job.sections:
        if stopped():
            break
        t = time.perf_counter()
        section = make(job.run_dir, lines.append)
        sections.append(section)
        seconds.append((f"report section: {_section_name(section, make)}", time.perf_counter() - t))
    return AlongsideResult(rows, tuple(sections), tuple(seconds), tuple(lines))


def _section_name(section: ExtraSection | None, make: Section) -> str:
    """A section's title, or its maker's name when it made none."""
    return section.title if section is not None else getattr(make, "__name__", "section")


@dataclass(frozen=True)
class CurriculumJob:
    """One dataset's curriculum, learned in a worker (picklable): where its demonstrations are,
    which dataset, the library file it writes, and how it learns (the neural modules included)."""

    data_dir: Path
    dataset: str
    library_path: Path
    config: CurriculumConfig


def learn_curriculum(job: CurriculumJob) -> CurriculumReport:
    """A worker's entry point: learn one dataset's curriculum into its library file."""
    return run_curriculum(job.data_dir, job.dataset, job.library_path, job.config)


def checkpoints_present(directory: Path) -> bool:
    """Whether every neural module's checkpoint file is there (a corrupt one is found on loading)."""
    return all((directory / name).is_file() for name in CHECKPOINT_FILES.values())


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

    def took(what: str, since: float) -> None:
        """Record a step's wall time for the report's Timings table, and say it in the log."""
        seconds = timings[f"{what}, s"] = time.perf_counter() - since
        log(f"  {what}: {seconds:.1f} s")

    processes = config.parallel.workers > 1 and config.parallel.backend == "processes"
    if processes:
        # The fork server imports torch, PyBullet and spg while the neural modules load; every
        # pool below (data, evaluations, sweeps) then forks its workers from it in milliseconds.
        warm_up(POOL_MODULES)
    data = run_dir / "data"
    job = LearningData(data, config.seed, config.images, config.parallel)
    background = None
    stop_file = run_dir / ".pre-trained"
    if config.neural and processes and not checkpoints_present(config.neural_dir or default_dir()):
        # Pre-training trains on one thread: the learning demonstrations, then the baselines and
        # the sections that need neither the neural modules nor the libraries, are made meanwhile
        # in one other process (the same files: every demonstration's seed is its own).
        log(
            "generating the learning demonstrations of Datasets I and II in the background, then "
            f"the baselines and {len(config.alongside)} report sections"
        )
        background = in_background(
            run_alongside,
            AlongsideJob(
                dataclasses.replace(job, parallel=ParallelConfig(), progress=False),
                run_dir,
                config.baselines,
                config.alongside,
                stop_file,
            ),
        )
    t = time.perf_counter()
    if config.neural:
        try:
            curriculum, neural_section = _with_neural(curriculum, config.neural_dir, log)
        except BaseException:
            if background is not None:
                background.stop()
            raise
        extras.append(neural_section)
        took("neural modules (load, or pre-train when missing)", t)
    alongside: AlongsideResult | None = None
    if background is not None:
        t = time.perf_counter()
        stop_file.touch()  # the other process starts nothing new; what it has not begun runs here
        try:
            alongside = background.result()
        finally:
            stop_file.unlink(missing_ok=True)
        took("waited for the work alongside pre-training", t)
        for line in alongside.log:
            log(f"  (alongside) {line}")
        for what, seconds in alongside.seconds:
            timings[f"{what} (alongside pre-training), s"] = seconds
            log(f"  {what} (alongside pre-training): {seconds:.1f} s")
    else:
        t = time.perf_counter()
        log("generating the learning demonstrations of Datasets I and II (physics, settled keyframes)")
        write_learning_data(job)
        took("data generation (Datasets I and II learning demos)", t)

    t = time.perf_counter()
    log("learning the curricula of Datasets I and II from primitives only, one process each")
    jobs = [CurriculumJob(data, ds, run_dir / f"library_{ds}.json", curriculum) for ds in ("I", "II")]
    reports: dict[str, CurriculumReport] = {}
    for ds, rep in zip(("I", "II"), run_all(learn_curriculum, jobs, config.parallel)):
        reports[ds] = rep
        log(f"  Dataset {ds}: {sum(r.ok for r in rep.records)}/{len(rep.records)} concepts learned")
        if on_step is not None:
            for i, rec in enumerate(rep.records, 1):
                on_step(rec, i, len(rep.records))
    took("curricula of Datasets I and II (15 concepts each)", t)
    libs = {ds: load_library(job.library_path) for ds, job in zip(("I", "II"), jobs)}
    libs["III"] = libs["I"]

    t = time.perf_counter()
    analytic = EvalConfig(physics=config.physics_eval, fast_path=False)
    settings = [analytic]
    if config.neural:
        settings.append(dataclasses.replace(analytic, neural_execution=True))
    log(
        "evaluating on the test tasks of Datasets I, II, III"
        + (", the learned programs executing analytic and with the neural move_head" if config.neural else "")
    )
    # One pass: each task's layout and gold runs serve both settings.
    report, *neural_report = evaluate_settings(libs, ("I", "II", "III"), settings, parallel=config.parallel)
    took("evaluation (I, II, III)" + (", analytic and neural move_head" if config.neural else ""), t)
    if neural_report:
        extras.append(_tables_section(neural_report[0]))
    if alongside is not None and alongside.baselines is not None:
        rows, notes = alongside.baselines
        report = dataclasses.replace(report, baselines=rows, notes=(*report.notes, *notes))
    elif config.baselines is not None:
        t = time.perf_counter()
        rows, notes = config.baselines(run_dir, log)
        report = dataclasses.replace(report, baselines=rows, notes=(*report.notes, *notes))
        took("baselines SD, SD+G (train small models, evaluate)", t)

    t = time.perf_counter()
    log("rendering each learned concept at an in-distribution and an out-of-distribution size")
    names = [n for n in CURRICULUM if n in libs["I"].names]
    pictures = concept_pictures(libs["I"].concepts(), names, run_dir / "pictures", sizes=config.picture_sizes)
    took("pictures", t)

    made = dict(zip(config.alongside, alongside.sections)) if alongside is not None else {}
    for make in config.extra_sections:
        if make in made:
            section = made[make]
        else:
            t = time.perf_counter()
            section = make(run_dir, log)
            took(f"report section: {_section_name(section, make)}", t)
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
