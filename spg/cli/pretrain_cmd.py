"""`spg pretrain`: train the neural modules on the twin-towers corpus."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from spg.cli.app import app
from spg.cli.console import stdout_console
from spg.cli.options import BACKEND_HELP, RAY_ADDRESS_HELP, WORKERS_HELP, UsageError, parallel_config
from spg.perception.defaults import GROUNDING_SCENES


@app.command("pretrain")
def pretrain_command(
    out: Path | None = typer.Option(
        None, "--out", help="Checkpoint folder (default $SPG_NEURAL_DIR or .spg/neural)."
    ),
    demos: int = typer.Option(5000, "--demos", help="Twin-towers demonstrations in the corpus."),
    seed: int = typer.Option(0, "--seed"),
    corpus_source: str = typer.Option(
        "lattice",
        "--corpus-source",
        help="lattice (exact settled positions, ~2 s) or sim (recorded through PyBullet, ~4 min).",
    ),
    as_json: bool = typer.Option(False, "--json"),
    grounding: bool = typer.Option(
        True, "--grounding/--no-grounding", help="Also train the visual grounding network on renders."
    ),
    grounding_scenes: int = typer.Option(
        GROUNDING_SCENES,
        "--grounding-scenes",
        help="Rendered scenes the grounding network trains on (~19 crops each; 35% hold only loose blocks).",
    ),
    workers: int | None = typer.Option(None, "--workers", help=WORKERS_HELP),
    backend: str = typer.Option("processes", "--backend", help=BACKEND_HELP),
    ray_address: str | None = typer.Option(None, "--ray-address", help=RAY_ADDRESS_HELP),
) -> None:
    """Pre-train move_head, pi_neural, the on-table classifier and the VAE; print held-out accuracies.

    Then (unless --no-grounding) the visual grounding network: a CNN over object crops trained
    from scratch on renders of block towers, saved as grounding.pt beside the other checkpoints.
    """
    import dataclasses

    from spg.neural.planner_modules import default_dir
    from spg.neural.train import PretrainConfig, pretrain

    if corpus_source not in ("lattice", "sim"):
        raise UsageError(f"--corpus-source: expected lattice or sim, got {corpus_source!r}")
    if demos < 50:
        raise UsageError("--demos: at least 50 demonstrations are needed")
    base = PretrainConfig()
    config = dataclasses.replace(
        base,
        seed=seed,
        corpus=dataclasses.replace(base.corpus, n_demos=demos, seed=seed, source=corpus_source),
    )
    if grounding_scenes < 10:
        raise UsageError("--grounding-scenes: at least 10 scenes are needed")
    target = out or default_dir()
    report = pretrain(
        target, config, progress=not as_json, parallel=parallel_config(workers, backend, ray_address)
    )
    grounding_line = ""
    if grounding:
        from spg.perception.grounding_train import GroundingTrainConfig, save_grounder, train_grounding

        model, g = train_grounding(GroundingTrainConfig(scenes=grounding_scenes, seed=seed))
        save_grounder(model, target, g)
        grounding_line = (
            f"grounding: {g.crops} crops, training accuracy colour {g.color_accuracy:.3f} / "
            f"shape {g.shape_accuracy:.3f}, {g.seconds:.0f} s"
        )
    if as_json:
        print(
            json.dumps(
                {
                    "seconds": report.total_seconds,
                    "checkpoints": [str(p) for p in report.checkpoints],
                    "summary": str(report),
                    "grounding": grounding_line,
                }
            )
        )
        return
    c = stdout_console()
    c.print(report.table())
    if grounding_line:
        c.print(grounding_line)
    c.print(f"checkpoints: {target} ({report.total_seconds:.0f} s)")
