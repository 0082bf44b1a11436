"""`spg demos record`: a demonstration made by hand from lattice cells, no program written."""

from __future__ import annotations

import time
from pathlib import Path

import typer

from spg.cli.console import stdout_console
from spg.core.errors import BadInputError

OBSERVATIONS = ("full", "images")


def parse_at(text: str | None) -> tuple[float, float] | None:
    """'X,Y' (metres, world frame) -> (x, y)."""
    if text is None:
        return None
    try:
        x, y = (float(v) for v in text.split(","))
    except ValueError:
        raise BadInputError(f"--at: cannot read {text!r} (expected X,Y in metres, e.g. 0.1,-0.05)") from None
    return x, y


def record(
    instruction: str = typer.Option(
        ..., "--instruction", help='What is built, e.g. "build a castle of size 2 using red cubes".'
    ),
    cells: Path = typer.Option(
        ...,
        "--cells",
        help="CELLS.json: [[0,0,0],[1,0,0],...] (x right, y back, z up, from the head's start) "
        'or {"cells": [...], "blocks": \\[ids...]}.',  # escaped: rich markup would eat [ids...]
    ),
    scene: Path | None = typer.Option(
        None, "--scene", help="Scene file (or RESULT.json) with the blocks; default a seeded random scene."
    ),
    at: str | None = typer.Option(
        None, "--at", help="Head start X,Y in metres (default: random free place)."
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the random scene and head start."),
    observations: str = typer.Option(
        "full",
        "--observations",
        help="full (objects from the simulator) | images (only RGB-D + camera; learned through perception).",
    ),
    images: bool = typer.Option(True, "--images/--no-images", help="Render RGB-D keyframes."),
    out: Path = typer.Option(..., "--out", help="Demonstration folder to write (new or empty)."),
) -> None:
    """Record a demonstration by hand: place blocks at the given cells with physics, keyframe each step."""
    from spg.demos.cells_file import load_cells_file
    from spg.demos.record import write_hand_demo
    from spg.demos.scene_file import load_scene_file
    from spg.world.config import WorldConfig

    if observations not in OBSERVATIONS:
        raise BadInputError(
            f"--observations: expected one of {', '.join(OBSERVATIONS)}, got {observations!r}"
        )
    t0 = time.perf_counter()
    placements = load_cells_file(cells)
    loaded = load_scene_file(scene) if scene is not None else None
    path = write_hand_demo(
        instruction,
        placements,
        out,
        seed=seed,
        scene_blocks=loaded.blocks if loaded is not None else None,
        at=parse_at(at),
        config=loaded.world if loaded is not None else WorldConfig(),
        render=images,
        source=str(cells),
        images_only_file=observations == "images",
    )
    n = len(placements.cells)
    stdout_console().print(
        f"recorded {n} placement{'s' if n != 1 else ''} -> {path} in {time.perf_counter() - t0:.1f} s"
    )
