"""`spg baseline train`: train a baseline (the paper's purely neural StructDiffusion rows)."""

from __future__ import annotations

from pathlib import Path

import typer

from spg.baselines.registry import BASELINE_KINDS
from spg.cli.console import stderr_console, stdout_console

app = typer.Typer(no_args_is_help=True, help="Baselines measured beside SPG (spg eval --baseline).")


@app.command("train")
def train(
    kind: str = typer.Option("neural", "--kind", help="Baseline kind: " + " | ".join(BASELINE_KINDS)),
    data: list[Path] = typer.Option(..., "--data", help="Learning demonstrations (e.g. data/I); repeatable."),
    out: Path = typer.Option(..., "--out", help="Model file to write (atomically), e.g. model.pt."),
    seed: int = typer.Option(0, "--seed"),
    steps: int | None = typer.Option(
        None, "--steps", help="Optimiser steps per network (default 3000; --small 200)."
    ),
    small: bool = typer.Option(
        False, "--small", help="A small, fast model (200 steps, width 32, 10 diffusion steps)."
    ),
    discriminator_steps: int | None = typer.Option(
        None,
        "--discriminator-steps",
        help="Steps of the SD+G learned discriminator (default 1000; --small 300; 0: none, SD+G then "
        "needs the analytic ranking).",
    ),
) -> None:
    """Train on the same learning demonstrations SPG learns from; print data size and time."""
    import dataclasses

    from spg.baselines.checkpoint import BaselineError, save_baseline
    from spg.baselines.train import SMALL, TrainConfig, load_demos

    if kind not in BASELINE_KINDS:
        raise BaselineError(f"--kind: unknown baseline kind {kind!r} (choose {', '.join(BASELINE_KINDS)})")
    if steps is not None and steps < 1:
        raise BaselineError("--steps must be at least 1")
    if discriminator_steps is not None and discriminator_steps < 0:
        raise BaselineError("--discriminator-steps must be 0 or more")
    base = SMALL if small else TrainConfig()
    config = dataclasses.replace(
        base,
        seed=seed,
        steps=steps or base.steps,
        discriminator_steps=base.discriminator_steps if discriminator_steps is None else discriminator_steps,
    )
    demos, files = load_demos(data)
    err = stderr_console()
    model = BASELINE_KINDS.get(kind).train(
        demos, config, kind, lambda m: err.print(f"[dim]{m}[/]"), [str(f) for f in files]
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
    stdout_console().print(
        f"trained baseline [bold]{kind}[/] on {t['demonstrations']} demonstrations "
        f"({t['examples_seen']} examples seen in {2 * config.steps} steps{extra}) in {t['seconds']:.1f} s -> {out}"
    )
