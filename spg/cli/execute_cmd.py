"""`spg execute`: run a concept call in the simulator and write RESULT.json (and a picture)."""

from __future__ import annotations

import json
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np
import typer

from spg.cli.app import app
from spg.cli.build_outputs import BuildOutputs, replay_option, robot_option, video_option
from spg.cli.console import stdout_console
from spg.cli.options import UsageError
from spg.core.files import write_text_atomic
from spg.demos.scene_file import scene_json

if TYPE_CHECKING:
    from spg.core.types import Vec3
    from spg.demos.episode import EpisodeResult
    from spg.lang import ConceptDef


def write_json_atomic(data: dict[str, object], path: Path) -> None:
    """Write JSON via a temp file and rename, so a crash never leaves half a file."""
    write_text_atomic(path, json.dumps(data, indent=1))


def result_json(call: str, seed: int, start_head: Vec3, result: EpisodeResult) -> dict[str, object]:
    """RESULT.json's keys of an executed episode (`spg execute`)."""
    return {
        "call": call,
        "seed": seed,
        "edge": result.edge,
        "start_head": list(start_head),
        "error": result.error,
        "all_supported": result.all_supported,
        "initial_scene": scene_json(result.initial),
        "final_scene": scene_json(result.final),
        "actions": list(result.trace.steps),
        "placements": [
            {
                "object_id": p.object_id,
                "target": list(p.target),
                "final": list(p.final),
                "supported": p.supported,
                "reason": p.reason,
            }
            for p in result.trace.placements
        ],
    }


def load_concepts(library: Path | None, program: Path | None) -> dict[str, ConceptDef]:
    """Concepts from a library file or a program file (plus the paper's, which it may call)."""
    from spg.concepts import paper_concepts
    from spg.lang import parse_program
    from spg.library import load_library

    if (library is None) == (program is None):
        raise UsageError("give exactly one of --library LIB or --program FILE.py")
    if library is not None:
        return load_library(library).concepts()
    assert program is not None  # exactly one of the two is given
    if not program.exists():
        raise UsageError(f"{program}: no such program file")
    base = paper_concepts()
    defs = parse_program(program.read_text(), source=str(program), known_concepts=base)
    return {**base, **{d.name: d for d in defs}}


@app.command("execute")
def execute(
    call: str = typer.Option(..., "--call", help="e.g. \"staircase(5, filter('red', 'cube'))\""),
    library: Path | None = typer.Option(None, "--library"),
    program: Path | None = typer.Option(None, "--program"),
    seed: int = typer.Option(0, "--seed", help="Scene seed."),
    out: Path = typer.Option(..., "--out", help="RESULT.json to write."),
    png: Path | None = typer.Option(None, "--png", help="Picture of the final scene."),
    distractors: int = typer.Option(6, "--distractors"),
    perception: bool = typer.Option(
        False, "--perception", help="Evaluate filter with the grounding module on rendered images."
    ),
    neural_dir: Path | None = typer.Option(
        None,
        "--neural-dir",
        help="Where the grounding checkpoint is (default $SPG_NEURAL_DIR or .spg/neural).",
    ),
    robot: str = robot_option(),
    video: Path | None = video_option(),
    replay: Path | None = replay_option(),
) -> None:
    """Execute a call on a random scene with physics; write the initial/final scenes and the actions."""
    from spg.demos.episode import layout_for, run_episode, task_of_call
    from spg.lang import ExecutionError, parse_call
    from spg.robot.results import add_robot_fields
    from spg.world.config import WorldConfig
    from spg.world.tabletop import TabletopEnv

    concepts = load_concepts(library, program)
    parsed = parse_call(call, concepts)
    if any(s < 1 for s in task_of_call(parsed).sizes):
        raise UsageError(f"--call: sizes must be at least 1 in {call!r}")
    config = WorldConfig()
    outputs = BuildOutputs.start(robot, video, replay)
    bot = outputs.robot
    layout = layout_for(concepts, parsed, np.random.default_rng(seed), config, distractors, region=bot.region)
    from spg.cli.console import stderr_console
    from spg.perception.loaders import grounder_from
    from spg.perception.selector import GroundedSelector

    selectors: list[GroundedSelector] = []
    grounder = grounder_from(neural_dir, stderr_console().print)() if perception else None

    def grounded(env: TabletopEnv) -> GroundedSelector:
        assert grounder is not None
        selectors.append(GroundedSelector(env, grounder))
        return selectors[-1]

    selector_for = grounded if perception else None
    with TabletopEnv(config, placer=bot.placer) as env:
        result = run_episode(
            concepts, call, layout, config, seed=seed, png=png, env=env, selector_for=selector_for
        )
    data = result_json(call, seed, layout.start, result)
    add_robot_fields(data, bot, result.trace.placements, result.final, result.error)
    if selectors:
        data["perceived"] = {"filters": selectors[0].to_json()}
    write_json_atomic(data, out)
    outputs.finish()
    n = len(result.trace.placements)
    fell = sum(not p.supported for p in result.trace.placements)
    if result.error:
        raise ExecutionError(f"{result.error} (the run so far is in {out})")
    if fell:
        raise ExecutionError(
            f"{call}: {fell} of {n} blocks did not stay where they were placed: the structure "
            f"does not stand (details in {out})"
        )
    extras = "".join(f", {f}" for f in (png, video, replay) if f)
    stdout_console().print(f"{call}: {n} blocks placed, all standing -> {out}{extras}")
