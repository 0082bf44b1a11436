"""`spg do`: follow an instruction with constraints in a scene (paper §5, Q4)."""

from __future__ import annotations

import json
from pathlib import Path

import typer

from spg.cli.app import app
from spg.cli.build_outputs import BuildOutputs, replay_option, robot_option, video_option
from spg.cli.console import stderr_console, stdout_console, styled
from spg.core.errors import BadInputError
from spg.core.files import write_text_atomic

_HELP = """Follow an instruction with constraints: read it, ground it in the scene with Z3, build it with
physics, re-check every constraint on the final scene.

Constraints (combine with "and", commas, more sentences; everyday phrasings, questions and
"please" are fine): neighbour relations on colour or shape ("all blocks have the same color as
the block to their left", "every block on top of a red block is blue"; left/right/front/back/on
top/below); near ("no green block is next to a blue one", "blue blocks never touch", "every green
block is next to a blue one": sharing a face); alternation ("alternating blue and red blocks",
"red and blue in turns", in build order); counts ("exactly/at least/at most 2 blocks are blue",
"two green and three red blocks", "only lego", "no dice", "the rest red"); positions ("the bottom
block is white", "the top one is red": the lowest/highest layer; "starts with a green block",
"ends with", "the middle block is yellow": in build order); "all the same colour", "every block a
different colour"; totals ("a tower of total 6 blocks", "a staircase of 10 blocks"), base widths
("a pyramid whose base is 7 blocks wide"); sizes from the scene ("having the same height as the
existing tower of white dice"). Constraints range over the blocks placed. When the scene holds
built blocks of the kind asked for, or the --at cells are taken, goal-conditioned planning
reuses what already stands right, unstacks and restacks to replace wrong blocks, clears the
cells, and prints the plan in words; otherwise loose blocks are used and what is built stays
where it is. Structures the instruction refers to never move.

Exit codes: 0 done; 2 bad input; 3 unknown concept (give --demos); 4 cannot be done
(unsatisfiable, not enough blocks, no room). On 2, 3 and 4 nothing moves and no RESULT.json is
written."""


def _parse_at(text: str | None) -> tuple[float, float] | None:
    """'X,Y' in metres."""
    if text is None:
        return None
    parts = text.split(",")
    try:
        if len(parts) != 2:
            raise ValueError
        return (float(parts[0]), float(parts[1]))
    except ValueError:
        raise BadInputError(f"--at: expected X,Y in metres (e.g. 0.1,-0.05), got {text!r}") from None


@app.command("do", help=_HELP)
def do(
    instruction: str = typer.Argument(..., help="The instruction, in English."),
    library: Path = typer.Option(..., "--library", help="Library of learned concepts."),
    scene: Path | None = typer.Option(
        None, "--scene", help="Scene file to act in (a RESULT.json too: its final scene)."
    ),
    seed: int = typer.Option(0, "--seed", help="Seed of the random scene made without --scene."),
    at: str | None = typer.Option(
        None, "--at", help="X,Y (m): the head starts at the table cell centred there (default: a free one)."
    ),
    demos: list[Path] = typer.Option(
        [], "--demos", help="Demonstrations of a concept the library lacks (repeatable); learned first."
    ),
    out: Path = typer.Option(..., "--out", help="RESULT.json to write."),
    png: Path | None = typer.Option(None, "--png", help="Picture of the final scene."),
    as_json: bool = typer.Option(False, "--json", help="Print RESULT.json on stdout too."),
    analytic: bool = typer.Option(
        False, "--analytic", help="Learning with --demos: analytic move_head instead of the neural modules."
    ),
    expansions: int | None = typer.Option(
        None, "--expansions", help="Learning with --demos: MCTS budget (default: the learner's)."
    ),
    perception: bool = typer.Option(
        False,
        "--perception",
        help="Act on what the camera sees: the blocks reasoned, planned and acted over are the "
        "detections (position from depth, words from pixels); each move picks what lies at the "
        "perceived position; RESULT.json adds `perceived` and `checks_perceived` (the scenes and "
        "`checks` stay the simulator's ground truth).",
    ),
    goal_grounding: str = typer.Option(
        "neural",
        "--goal-grounding",
        help="With --perception, the goal planner's on-table check and free-table sampler: neural "
        "(the pre-trained classifier and VAE) or analytic.",
    ),
    views: int = typer.Option(
        1,
        "--views",
        help="With --perception: cameras it looks with, 1 or 2 (the second looks from across the table).",
    ),
    nudge_after: int = typer.Option(
        0,
        "--nudge-after",
        hidden=True,
        help="Test hook: knock the K-th placed block off (with --perception).",
    ),
    neural_dir: Path | None = typer.Option(
        None,
        "--neural-dir",
        help="Where the grounding checkpoint is (default $SPG_NEURAL_DIR or .spg/neural).",
    ),
    robot: str = robot_option(),
    video: Path | None = video_option(),
    replay: Path | None = replay_option(),
    llm_url: str | None = typer.Option(
        None,
        "--llm-url",
        help="Read the instruction with an LLM at this OpenAI-compatible URL (key: $SPG_LLM_API_KEY); "
        "its JSON answer is validated into typed constraints, a refused answer is exit 2.",
    ),
    llm_model: str | None = typer.Option(None, "--llm-model", help="Model name for --llm-url."),
) -> None:
    from spg.agent.agent import Surroundings, do_instruction, missing_concepts, unknown_concept_error
    from spg.agent.reader_registry import READERS, ReaderOptions
    from spg.demos.scene_file import load_scene_file
    from spg.lang import ExecutionError
    from spg.library import LibraryError, load_library
    from spg.robot.results import add_robot_fields

    err = stderr_console()
    where = _parse_at(at)
    outputs = BuildOutputs.start(robot, video, replay)
    bot = outputs.robot
    for d in demos:
        if not d.exists():
            raise BadInputError(f"--demos: {d}: no such folder")
    try:
        lib = load_library(library, missing_ok=bool(demos))
    except LibraryError as exc:
        raise BadInputError(str(exc)) from None
    reader_name = "llm" if llm_url or llm_model else "grammar"
    if reader_name == "llm":
        from spg.llm import reading as _llm_reading  # noqa: F401  (registers the reader `llm`)
    options = ReaderOptions(llm_url, llm_model, tuple(lib.concepts()), allow_new=bool(demos))
    reading = READERS.get(reader_name)(options)(instruction)
    surroundings = None
    if scene is not None:
        sf = load_scene_file(scene)
        surroundings = Surroundings(sf.blocks, sf.world)
    if demos:  # colour words perception does not know are learned from the demonstrations first
        from spg.library.learner import find_demo_files
        from spg.neural.planner_modules import default_dir
        from spg.perception.word_learning import learn_new_words

        learn_new_words(find_demo_files(demos), neural_dir or default_dir(), err.print)
    missing = missing_concepts(reading, lib.concepts())
    if missing and demos:
        from spg.agent.learning import learn_missing
        from spg.cli.options import LEARN_DEFAULTS, plan_config
        from spg.library.learner import LearnConfig
        from spg.perception.loaders import demo_reader

        budget = expansions if expansions is not None else LEARN_DEFAULTS.plan.expansions
        config = LearnConfig(plan=plan_config("mcts+l+p", budget, analytic))
        lib, missing = learn_missing(
            missing,
            demos,
            lib,
            library,
            config,
            log=lambda m: err.print(m),
            read=demo_reader(neural_dir, err.print),
        )
    if missing:
        raise unknown_concept_error(missing, str(library), instruction, reading.name_words)
    perceive = None
    if goal_grounding not in ("neural", "analytic"):
        raise BadInputError(f"--goal-grounding: expected neural or analytic, got {goal_grounding!r}")
    if nudge_after and not perception:
        raise BadInputError("--nudge-after is a test hook of --perception")
    if perception:
        from spg.perception.acting import nudge_last, sight_of
        from spg.perception.loaders import grounder_from
        from spg.perception.views import views as cameras_of

        if views not in (1, 2):
            raise BadInputError(f"--views: 1 or 2, got {views}")
        disturb = nudge_last(nudge_after) if nudge_after else None
        cams = cameras_of(views) if views > 1 else ()
        perceive = sight_of(grounder_from(neural_dir, err.print)(), disturb=disturb, cameras=cams)
    outcome = do_instruction(
        reading,
        lib.concepts(),
        surroundings,
        seed=seed,
        at=where,
        png=png,
        library_name=str(library),
        perceive=perceive,
        robot=bot,
        planner_grounding=goal_grounding,
        neural_dir=neural_dir,
    )
    data = outcome.result(seed)
    ex = outcome.execution
    add_robot_fields(data, bot, ex.placements, ex.final, outcome.error)
    write_text_atomic(out, json.dumps(data, indent=1))
    outputs.finish()
    if as_json:
        print(json.dumps(data))
    n = len(outcome.execution.placements)
    if outcome.error:
        raise ExecutionError(f"{outcome.error} (the run is in {out})")
    if not as_json:
        con = stdout_console()
        con.print(f"understood: {data['understood']}")
        con.print(f"call: {data['call']}")
        for c in outcome.checks:
            con.print(styled("  ", ("ok", "green") if c.satisfied else ("failed", "red"), f" {c.constraint}"))
        if outcome.execution.words:
            con.print("plan: " + ", ".join(outcome.execution.words))
        con.print(f"{n} blocks placed, all checks satisfied -> {out}" + (f", {png}" if png else ""))
