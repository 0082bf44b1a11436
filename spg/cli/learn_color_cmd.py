"""`spg learn-color`: a new colour word for the grounding network, from images-only demonstrations."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from spg.cli.app import app
from spg.cli.console import stderr_console, stdout_console
from spg.cli.options import UsageError


@app.command("learn-color")
def learn_color(
    dirs: list[Path] = typer.Argument(
        ..., help="Images-only demonstrations of a known concept using the new colour."
    ),
    word: str = typer.Option(
        ..., "--word", help="The new colour word, as the instructions say it (e.g. chocolate)."
    ),
    neural_dir: Path | None = typer.Option(
        None,
        "--neural-dir",
        help="Where grounding.pt is read and written (default $SPG_NEURAL_DIR or .spg/neural).",
    ),
    iterations: int = typer.Option(150, "--iterations", help="Training iterations of the new embedding."),
    seed: int = typer.Option(0, "--seed"),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """Learn the embedding of a colour word with everything else frozen; store it in grounding.pt."""
    from spg.demos.images_schema import is_images_only, load_images_demonstration
    from spg.library.learner import find_demo_files
    from spg.neural.planner_modules import default_dir
    from spg.perception.grounding_train import (
        CHECKPOINT_FILE,
        GroundingReport,
        save_grounder,
    )
    from spg.perception.models import DEFAULT_GROUNDER, GROUNDERS
    from spg.perception.new_word import NewWordConfig, learn_color_word
    from spg.sketch.parser import parse_instruction

    if iterations < 1:
        raise UsageError("--iterations: at least 1")
    files = find_demo_files(dirs)
    demos = []
    for f in files:
        if not is_images_only(f):
            raise UsageError(f"{f}: not an images-only demonstration (generate with --observations images)")
        demo = load_images_demonstration(f)
        said = parse_instruction(demo.instruction).color
        if said != word:
            raise UsageError(f"{f}: the instruction names colour {said!r}, not {word!r}")
        demos.append((demo, f.parent))
    directory = neural_dir or default_dir()
    grounder = GROUNDERS.get(DEFAULT_GROUNDER).ensure(directory, stderr_console().print)
    result = learn_color_word(word, demos, grounder, NewWordConfig(iterations=iterations, seed=seed))
    path = save_grounder(
        result.grounder, directory, GroundingReport(0, 0.0, float("nan"), float("nan")), CHECKPOINT_FILE
    )
    if as_json:
        print(
            json.dumps(
                {
                    "word": word,
                    "demonstrations": len(demos),
                    "loss": result.losses[-1],
                    "checkpoint": str(path),
                }
            )
        )
        return
    stdout_console().print(
        f"learned colour {word!r} from {len(demos)} demonstration(s) (loss {result.losses[0]:.3f} -> "
        f"{result.losses[-1]:.3f}); everything else unchanged -> {path}"
    )
