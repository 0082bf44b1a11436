"""`spg baseline train`: train a baseline (the paper's purely neural StructDiffusion rows)."""

from __future__ import annotations

from pathlib import Path

import typer

from spg.baselines.registry import BASELINE_KINDS
from spg.cli.console import stderr_console, stdout_console, styled

app = typer.Typer(no_args_is_help=True, help="Baselines measured beside SPG (spg eval --baseline).")


@app.command("train")
def train(
    kind: str = typer.Option("neural", "--kind", help="Baseline kind: " + " | ".join(BASELINE_KINDS)),
    data: list[Path] = typer.Option(..., "--data", help="Learning demonstrations (e.g. data/I); repeatable."),
    out: Path = typer.Option(..., "--out", help="Model file to write (atomically), e.g. model.pt."),
    seed: int = typer.Option(0, "--seed"),
    steps: int | None = typer.Option(
        None,
        "--steps",
        help="The most optimiser steps per network (default 8000); training stops earlier by its "
        "stopping rule on a validation split of the demonstrations.",
    ),
    small: bool = typer.Option(
        False,
        "--small",
        help="A smaller model (width 32, 20 diffusion steps, 8 phrasings), same stopping rule.",
    ),
    discriminator_steps: int | None = typer.Option(
        None,
        "--discriminator-steps",
        help="Steps of the SD+G learned discriminator (default 1000; --small 300; 0: none, SD+G then "
        "needs the analytic ranking).",
    ),
    train_demos: int = typer.Option(
        0,
        "--train-demos",
        help="Add N learning demonstrations generated from the gold programs (sizes of Dataset I; "
        "for the data-scaling curve).",
    ),
    train_names: str = typer.Option(
        "I", "--train-names", help="Concept names of the generated demonstrations: I (tower) or II (rewot)."
    ),
    max_seconds: float | None = typer.Option(
        None, "--max-seconds", help="Wall-clock budget of the training (the best weights so far are kept)."
    ),
) -> None:
    """Train on the same learning demonstrations SPG learns from; print data size, steps, time, fit."""
    import dataclasses

    from spg.baselines.checkpoint import BaselineError, save_baseline
    from spg.baselines.generated import generated_demos
    from spg.baselines.train import SMALL, TrainConfig, load_demos

    if kind not in BASELINE_KINDS:
        raise BaselineError(f"--kind: unknown baseline kind {kind!r} (choose {', '.join(BASELINE_KINDS)})")
    if train_demos < 0:
        raise BaselineError("--train-demos must be 0 or more")
    if train_names.upper() not in ("I", "II"):
        raise BaselineError(f"--train-names: {train_names!r}, expected I or II")
    base = SMALL if small else TrainConfig()
    overrides: dict[str, object] = {"seed": seed, "max_seconds": max_seconds}
    if steps is not None:
        overrides["steps"] = steps
    if discriminator_steps is not None:
        overrides["discriminator_steps"] = discriminator_steps
    config = dataclasses.replace(base, **overrides)  # type: ignore[arg-type]
    demos, files = load_demos(data)
    sources = [str(f) for f in files]
    if train_demos:
        demos = demos + generated_demos(train_demos, seed, train_names)
        sources.append(f"+{train_demos} generated from the gold programs (sizes 3-5, lattice)")
    err = stderr_console()
    model = BASELINE_KINDS.get(kind).train(
        demos, config, kind, lambda m: err.print(styled((m, "dim"))), sources
    )
    save_baseline(model, out)
    t = model.training
    disc = t.get("discriminator")
    extra = (
        f"; discriminator: {disc['states']} real states, {disc['examples_seen']} examples seen, "
        f"held-out accuracy {disc['held_out_accuracy']}"
        if disc
        else ""
    )
    tr, va = t["fit"]["training"], t["fit"]["validation"]
    stops = "; ".join(f"{n}: {r['stopped_by']} at step {r['best_step']}" for n, r in t["networks"].items())
    stdout_console().print(
        styled(
            "trained baseline ",
            (kind, "bold"),
            f" on {t['demonstrations']} demonstrations "
            f"({t['training_split']} training, {t['validation_split']} validation; {t['examples_seen']} examples "
            f"seen in {t['steps']} steps; {stops}{extra}) in {t['seconds']:.1f} s -> {out}\n"
            f"fit: training scenes {tr['error_edges']:.3f} edges/block, IoU {tr['iou']:.3f}; "
            f"validation scenes {va['error_edges']:.3f} edges/block, IoU {va['iou']:.3f}",
        )
    )
