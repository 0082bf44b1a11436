"""`spg learn` and `spg curriculum`: learn concepts from demonstrations into a library."""

from __future__ import annotations

import json
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

import typer
from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn
from rich.syntax import Syntax

from spg.cli.app import app
from spg.cli.console import stderr_console, stdout_console, styled
from spg.cli.options import LEARN_DEFAULTS, UsageError, plan_config, search_help
from spg.core.errors import BadInputError
from spg.library.learner import LearnConfig
from spg.plan.variants import DEFAULT_VARIANT

if TYPE_CHECKING:
    from spg.library.curriculum import ConceptRecord


def _learn_config(
    search: str,
    expansions: int,
    threshold: float,
    analytic: bool,
    neural_dir: Path | None,
    allow_outliers: int = 0,
    proposer: str = "symbolic",
    llm_url: str | None = None,
    llm_model: str | None = None,
) -> LearnConfig:
    """The learning configuration the command-line values ask for (`allow_outliers` >= 0; the proposer
    from PROPOSERS)."""
    from spg.generalize.proposer import ProposerOptions
    from spg.llm.client import ChatClient, LLMConfig
    from spg.llm.registry import make_proposer
    from spg.llm.sketch import sketcher

    if allow_outliers < 0:
        raise BadInputError(f"--allow-outliers must be 0 or more, got {allow_outliers}")
    err = stderr_console()
    options = ProposerOptions(
        llm_url=llm_url, llm_model=llm_model, log=lambda m: err.print(styled((m, "yellow")))
    )
    if llm_url and not llm_model:
        raise BadInputError("--llm-url: give --llm-model NAME too")
    llm = ChatClient(LLMConfig(llm_url, llm_model or "")) if llm_url else None
    name = proposer.lower()
    return LearnConfig(
        plan=plan_config(search, expansions, analytic, neural_dir),
        threshold=threshold,
        allow_outliers=allow_outliers,
        proposer=make_proposer(name, options),
        proposer_name=name,
        sketcher=sketcher(llm) if llm else None,
        sketcher_name="llm" if llm else "grammar",
        llm_model=llm_model if llm and llm_model else "",
    )


ALLOW_OUTLIERS_HELP = (
    "How many demonstrations may disagree with the stored program (default 0: every one must be "
    "reproduced); the disagreeing ones are named by file path."
)


def _proposer_option() -> Any:
    """--proposer, its choices read from the registry (the LLM ones registered by spg.llm.registry)."""
    import spg.llm.registry  # noqa: F401  (registers llm, llm-scene-graph)
    from spg.generalize.proposer import PROPOSERS

    return typer.Option("symbolic", "--proposer", help="Generalize with: " + " | ".join(PROPOSERS.names()))


LLM_URL = typer.Option(
    None,
    "--llm-url",
    help="OpenAI-compatible base URL (key: $SPG_LLM_API_KEY): the LLM reads the instructions into "
    "signatures (Sketch) and, with --proposer llm|llm-scene-graph, proposes the programs.",
)
LLM_MODEL = typer.Option(None, "--llm-model", help="Model name for --llm-url.")


@app.command("learn")
def learn(
    dirs: list[Path] = typer.Argument(..., help="Demonstration folders (or demo.json files) of one concept."),
    library: Path = typer.Option(..., "--library", help="Library file to learn into (created if missing)."),
    search: str = typer.Option(DEFAULT_VARIANT, "--search", help=search_help()),
    expansions: int = typer.Option(
        LEARN_DEFAULTS.plan.expansions, "--expansions", help="MCTS expansion budget per demonstration."
    ),
    threshold: float = typer.Option(
        LEARN_DEFAULTS.threshold, "--threshold", help="Minimum verification score to store the program."
    ),
    analytic: bool = typer.Option(
        False,
        "--analytic",
        help="Analytic move_head and the oracle pruning stand-in instead of the neural modules.",
    ),
    neural_dir: Path | None = typer.Option(
        None, "--neural-dir", help="Checkpoints (default .spg/neural; trained if missing)."
    ),
    allow_outliers: int = typer.Option(0, "--allow-outliers", help=ALLOW_OUTLIERS_HELP),
    as_json: bool = typer.Option(False, "--json", help="Machine-readable result on stdout."),
    proposer: str = _proposer_option(),
    llm_url: str | None = LLM_URL,
    llm_model: str | None = LLM_MODEL,
) -> None:
    """Learn the concept named by the demonstrations' instructions and store it in the library.

    Images-only demonstrations whose instructions name a colour or shape word the grounding network
    does not know teach that word first (everything else frozen, as `spg learn-color`), then the concept.
    """
    from spg.library import load_library, save_library
    from spg.library.learner import find_demo_files, learn_concept
    from spg.neural.planner_modules import default_dir
    from spg.perception.loaders import demo_reader
    from spg.perception.word_learning import learn_new_words

    config = _learn_config(
        search, expansions, threshold, analytic, neural_dir, allow_outliers, proposer, llm_url, llm_model
    )
    files = find_demo_files(dirs)
    say = (stderr_console() if as_json else stdout_console()).print
    words = learn_new_words(files, neural_dir or default_dir(), say)
    read = demo_reader(neural_dir, stderr_console().print)
    demos = [read(f) for f in files]
    lib = load_library(library, missing_ok=True)
    outcome = learn_concept(demos, lib, config, sources=[str(f) for f in files])
    save_library(lib.with_entry(outcome.entry), library)
    if as_json:
        print(
            json.dumps(
                {
                    "concept": outcome.entry.name,
                    "score": outcome.score,
                    "source": outcome.entry.concept.source,
                    "seconds": outcome.seconds,
                    "candidates_tried": outcome.candidates_tried,
                    "library": str(library),
                    "scores": dict(zip([str(f) for f in files], outcome.scores)),
                    "outliers": list(outcome.outliers),
                    "unseen": list(outcome.unseen),
                    "new_words": [{"word": w.word, "kind": w.kind, "loss": w.loss} for w in words],
                    "verified": list(outcome.verified),
                    "other_order": list(outcome.other_order),
                    "plans": [
                        {
                            "verdict": p.verdict,
                            "best": str(p.best) if p.best else None,
                            "expansions": p.expansions,
                        }
                        for p in outcome.plans
                    ],
                }
            )
        )
        return
    out = stdout_console()
    out.print(
        styled(
            "learned ",
            (outcome.entry.name, "bold"),
            f" from {len(demos)} demonstration(s): "
            f"{len(demos) - len(outcome.outliers)} reproduced block for block, box similarity "
            f"{outcome.score:.3f}, {outcome.seconds:.2f} s, {outcome.candidates_tried} candidates",
        )
    )
    out.print("  verified: the stored program, run on each demonstration's first scene, against its blocks:")
    for line, p in zip(outcome.verified, outcome.plans):
        out.print(f"  {line}")
        out.print(styled(("    its plan (from the search): " + p.verdict, "dim")))
    for o in outcome.outliers:
        out.print(styled((f"  outlier (allowed to disagree): {o}", "yellow")))
    if outcome.other_order:
        out.print(
            "  built in another order than the program's (the final structure is the same): "
            + ", ".join(outcome.other_order)
        )
    if outcome.unseen:
        out.print("  at sizes no demonstration showed: " + "; ".join(outcome.unseen))
    out.print(Syntax(outcome.entry.concept.source, "python", theme="ansi_light", background_color="default"))
    out.print(f"saved to {library}")


@app.command("curriculum")
def curriculum(
    dataset: str = typer.Option("I", "--dataset", help="I (paper names) or II (reversed names)."),
    library: Path = typer.Option(..., "--library", help="Library file to write."),
    data: Path = typer.Option(
        Path("data"), "--data", help="Folder holding the datasets (from `spg demos datasets`)."
    ),
    search: str = typer.Option(DEFAULT_VARIANT, "--search", help=search_help()),
    expansions: int = typer.Option(LEARN_DEFAULTS.plan.expansions, "--expansions"),
    threshold: float = typer.Option(LEARN_DEFAULTS.threshold, "--threshold"),
    analytic: bool = typer.Option(
        False,
        "--analytic",
        help="Analytic move_head and the oracle pruning stand-in instead of the neural modules.",
    ),
    neural_dir: Path | None = typer.Option(
        None, "--neural-dir", help="Checkpoints (default .spg/neural; trained if missing)."
    ),
    resume: bool = typer.Option(False, "--resume", help="Keep concepts already in the library."),
    allow_outliers: int = typer.Option(0, "--allow-outliers", help=ALLOW_OUTLIERS_HELP),
    as_json: bool = typer.Option(False, "--json"),
    proposer: str = _proposer_option(),
    llm_url: str | None = LLM_URL,
    llm_model: str | None = LLM_MODEL,
) -> None:
    """Learn the 15 concepts in curriculum order, from primitives only, each reusing the ones before."""
    from spg.library.curriculum import CurriculumConfig, run_curriculum
    from spg.perception.loaders import demo_reader

    ds = dataset.upper()
    if ds not in ("I", "II"):
        raise UsageError(f"--dataset: expected I or II, got {dataset!r}")
    if not (data / ds).is_dir():
        raise UsageError(
            f"{data / ds}: no such dataset folder (create it with `spg demos datasets --out {data}`)"
        )
    cfg = CurriculumConfig(
        learn=_learn_config(
            search, expansions, threshold, analytic, neural_dir, allow_outliers, proposer, llm_url, llm_model
        ),
        resume=resume,
    )
    out = stdout_console() if not as_json else stderr_console()
    with Progress(
        TextColumn("[bold]curriculum {task.fields[ds]}[/]"),
        BarColumn(),
        TextColumn("{task.completed}/{task.total}"),
        TextColumn("{task.fields[now]}", markup=False),  # a concept's name, printed as it is
        TimeElapsedColumn(),
        console=out,
        transient=True,
        disable=not out.is_terminal,
    ) as bar:
        task = bar.add_task("", total=len(cfg.concepts), ds=ds, now="")

        def on_step(rec: ConceptRecord, i: int, n: int) -> None:
            status = (
                (
                    ("ok", "green"),
                    f" ({len(rec.scores) - len(rec.outliers)}/{len(rec.scores)} demonstrations "
                    f"reproduced block for block, similarity {rec.score:.3f})",
                )
                if rec.ok and rec.scores
                else (("ok", "green"), f" ({rec.message})")
                if rec.ok
                else (("failed", "red"), f" {rec.message}")
            )
            first = rec.source.splitlines()[0] if rec.source else ""
            bar.console.print(
                styled(
                    f"{i:2d}/{n} {rec.learned_as:22s} ", *status, f"  {rec.seconds:5.2f} s  ", (first, "dim")
                )
            )
            for o in rec.outliers:
                bar.console.print(styled((f"      outlier (allowed to disagree): {o}", "yellow")))
            if rec.other_order:
                bar.console.print(
                    "      built in another order (same final structure): " + ", ".join(rec.other_order)
                )
            bar.update(task, advance=1, now=rec.learned_as)

        report = run_curriculum(data, ds, library, cfg, on_step, demo_reader(neural_dir, out.print))
    learned = sum(r.ok for r in report.records)
    if as_json:
        print(
            json.dumps(
                {
                    "dataset": ds,
                    "seconds": report.seconds,
                    "library": str(library),
                    "records": [asdict(r) for r in report.records],
                }
            )
        )
    else:
        out.print(f"learned {learned}/{len(report.records)} concepts in {report.seconds:.1f} s -> {library}")
    if learned < len(report.records):
        raise typer.Exit(1)
