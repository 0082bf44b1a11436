"""The agent of `spg do`: read an instruction, ground it in the scene, execute, re-check (paper §5, Q4)."""

from __future__ import annotations

import dataclasses
import functools
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Mapping, Sequence

from spg.agent.checker import Check, check_scene
from spg.agent.executors import EXECUTORS, Execution, teleport_executor
from spg.agent.goal_bridge import goal_executor, scene_matters
from spg.agent.reading import Reading, read_instruction
from spg.agent.result import result_json
from spg.agent.scene_gen import random_scene
from spg.agent.slot_assignment import Grounding, ground
from spg.core.errors import BadInputError, CannotBeDoneError, UnknownConceptError
from spg.core.types import BlockSpec, Scene, Vec3
from spg.demos.episode import Region
from spg.lang import ConceptDef
from spg.world.config import WorldConfig
from spg.world.scenes import SceneError

if TYPE_CHECKING:
    from spg.agent.perceived_run import Sight, SightFactory
    from spg.robot.registry import Robot


@dataclass(frozen=True)
class Surroundings:
    """The scene to act in: its blocks, its world, and a free head start when generated (m)."""

    blocks: tuple[BlockSpec, ...]
    world: WorldConfig
    start: Vec3 | None = None


@dataclass(frozen=True)
class DoOutcome:
    """Everything one instruction led to, with the time (s) of each stage."""

    reading: Reading
    grounding: Grounding
    execution: Execution
    checks: tuple[Check, ...]
    timings: Mapping[str, float]
    error: str
    sight: Sight | None = None
    checks_perceived: tuple[Check, ...] = ()

    @property
    def ok(self) -> bool:
        """Executed without error and every check satisfied."""
        return not self.error

    def result(self, seed: int) -> dict[str, Any]:
        """The RESULT.json dict."""
        data = result_json(self.grounding, self.execution, self.checks, seed, self.error)
        if self.sight is not None:  # SPEC §11: what was seen, and every move by what was seen
            data["perceived"] = [b.to_json() for b in self.sight.initial]
            data["moves"] = self.sight.moves_json()
            data["checks_perceived"] = [
                {"constraint": c.constraint, "satisfied": c.satisfied, "detail": c.detail}
                for c in self.checks_perceived
            ]
            data.update(self.sight.extra_json())
        return data


def missing_concepts(reading: Reading, concepts: Mapping[str, ConceptDef]) -> list[str]:
    """Concepts the instruction names that the library lacks."""
    return [c for c in reading.concepts_needed if c not in concepts]


def unknown_concept_error(
    names: Sequence[str], library: str, instruction: str, words: Sequence[str] = ()
) -> UnknownConceptError:
    """The exit-3 error: names the concept (and the words its name was taken from), says how to provide
    demonstrations."""
    name = names[0]
    taken = f' (its name taken from the words "{" ".join(words)}")' if words else ""
    return UnknownConceptError(
        f"unknown concept {name!r}{taken}: the library {library} does not have it. Give demonstrations: "
        f"`spg demos generate --concept {name} [--program FILE.py] --sizes 3,4 --count 1 --out demos/{name}` "
        f"(or record your own), then `spg do {instruction!r} --library {library} --demos demos/{name}`"
    )


def surroundings_for(
    reading: Reading,
    concepts: Mapping[str, ConceptDef],
    seed: int,
    world: WorldConfig = WorldConfig(),
    region: Region | None = None,
) -> Surroundings:
    """A seeded random scene with the blocks the instruction needs plus distractors (within `region`)."""
    try:
        generated = random_scene(reading, concepts, seed, world, region=region)
    except SceneError as err:
        raise CannotBeDoneError(f"no scene can be laid out for this instruction: {err}") from None
    return Surroundings(generated.blocks, world, generated.start)


def do_instruction(
    instruction: str | Reading,
    concepts: Mapping[str, ConceptDef],
    surroundings: Surroundings | None = None,
    seed: int = 0,
    at: tuple[float, float] | None = None,
    executor: str = "teleport",
    png: Path | None = None,
    library_name: str = "the library",
    perceive: SightFactory | None = None,
    robot: Robot | None = None,
    planner_grounding: str = "analytic",
    neural_dir: Path | None = None,
) -> DoOutcome:
    """Follow one instruction in a scene (a seeded random one if None).

    Raises InstructionError (exit 2), UnknownConceptError (3) or CannotBeDoneError (4) before
    anything moves. at: the head start's table cell centre (m); executor: a name in EXECUTORS;
    png: a close-up picture of the final scene; robot: what places the blocks in physics
    (spg.robot.registry; its region bounds a random scene), for the teleport executor.
    perceive: when given (`--perception`), `perceive(env)` is the agent's sight of the scene
    (spg.agent.perceived_run.Sight, e.g. spg.perception.acting.PerceivedWorld): the blocks it
    reasons, plans and acts over are what it detects (spg.agent.perceived_run); the `checks`
    stay on the simulator's ground truth, `checks_perceived` are judged on the last image.
    planner_grounding: the goal planner's on-table check and place-random sampler under
    `perceive` ("neural": the pre-trained classifier and VAE of `neural_dir`; "analytic").
    """
    if executor not in EXECUTORS:
        raise BadInputError(f"unknown executor {executor!r} (choose {', '.join(EXECUTORS)})")
    t0 = time.perf_counter()
    reading = instruction if isinstance(instruction, Reading) else read_instruction(instruction)
    missing = missing_concepts(reading, concepts)
    if missing:
        raise unknown_concept_error(missing, library_name, reading.text)
    t1 = time.perf_counter()
    if surroundings is None:
        surroundings = surroundings_for(reading, concepts, seed, region=robot.region if robot else None)
    world = surroundings.world
    if perceive is not None:
        return _do_by_sight(
            reading,
            concepts,
            surroundings,
            seed,
            at,
            executor,
            png,
            (perceive, planner_grounding, neural_dir),
            robot,
            (t0, t1),
        )
    planning = executor == "teleport" and scene_matters(reading.filter_kind, surroundings.blocks, world)
    grounding, planning = _ground(reading, concepts, surroundings, at, planning, executor)
    t2 = time.perf_counter()
    placer = robot.placer if robot is not None else None
    if planning:  # blocks that matter to the goal: reuse, repair, clear (spg.goal)
        refs = tuple(i for f in grounding.references for i in f.block_ids)  # structures referred to stay
        execution = goal_executor(
            grounding.goal,
            concepts,
            surroundings.blocks,
            world,
            seed,
            png,
            at is not None,
            keep_still=refs,
            placer=placer,
            workspace=robot.region if robot is not None else None,
        )
    else:
        run = EXECUTORS.get(executor)
        if placer is not None and executor == "teleport":
            run = functools.partial(teleport_executor, placer=placer)
        execution = run(grounding.goal, surroundings.blocks, world, seed, png)
    return _checked(reading, concepts, grounding, execution, (t0, t1, t2))


def _ground(
    reading: Reading,
    concepts: Mapping[str, ConceptDef],
    surroundings: Surroundings,
    at: tuple[float, float] | None,
    planning: bool,
    executor: str,
) -> tuple[Grounding, bool]:
    """The reading grounded in the blocks (Z3), and whether goal-conditioned planning executes it."""
    seen, world, start = surroundings.blocks, surroundings.world, surroundings.start
    try:
        return ground(reading, concepts, seen, world, at, start, planning), planning
    except CannotBeDoneError as err:
        if planning or executor != "teleport" or at is None or "taken by block" not in str(err):
            raise
        # the --at cells are taken: goal-conditioned planning clears them
        return ground(reading, concepts, seen, world, at, start, True), True


def _checked(
    reading: Reading,
    concepts: Mapping[str, ConceptDef],
    grounding: Grounding,
    execution: Execution,
    times: tuple[float, float, float],
    sight: Sight | None = None,
) -> DoOutcome:
    """The outcome: the final scene checked on ground truth (and, by sight, on the last image)."""
    t0, t1, t2 = times
    if execution.goal is not None:
        grounding = dataclasses.replace(grounding, goal=execution.goal)
    t3 = time.perf_counter()
    goal = grounding.goal

    def checks_of(scene: Scene) -> tuple[Check, ...]:
        return check_scene(
            scene,
            concepts,
            reading.concept,
            grounding.sizes,
            goal.start,
            goal.edge,
            reading.filter_kind,
            reading.constraints,
            grounding.structure_text,
        )

    checks = checks_of(execution.final)
    t4 = time.perf_counter()
    failed = [c for c in checks if not c.satisfied]
    error = execution.error
    if not error and failed:
        error = "check failed on the final scene: " + "; ".join(
            f"{c.constraint} ({c.detail})" if c.detail else c.constraint for c in failed
        )
    timings = {
        "parse": t1 - t0,
        "solve": grounding.solution.seconds,
        "ground": t2 - t1,
        "execute": t3 - t2,
        "check": t4 - t3,
    }
    seen_checks = checks_of(sight.scene()) if sight is not None else ()
    return DoOutcome(reading, grounding, execution, checks, timings, error, sight, seen_checks)


def _do_by_sight(
    reading: Reading,
    concepts: Mapping[str, ConceptDef],
    surroundings: Surroundings,
    seed: int,
    at: tuple[float, float] | None,
    executor: str,
    png: Path | None,
    sight_of: tuple[SightFactory, str, Path | None],
    robot: Robot | None,
    times: tuple[float, float],
) -> DoOutcome:
    """`do` with the perceived scene as the agent's state (spg.agent.perceived_run)."""
    from spg.agent.perceived_run import named_colors, record, seen_specs, sighted_goal, sighted_teleport
    from spg.goal.types import GoalConfig
    from spg.world.tabletop import TabletopEnv
    from spg.world.truth import ground_truth

    if executor != "teleport":
        raise BadInputError(f"--perception acts in physics: the {executor!r} executor has no camera")
    world = surroundings.world
    perceive, planner_grounding, neural_dir = sight_of
    with TabletopEnv(world, placer=robot.placer if robot is not None else None) as env:
        with ground_truth("the world is laid out"):
            initial = env.reset(seed=seed, blocks=surroundings.blocks)
        sight = perceive(env)
        seen = dataclasses.replace(surroundings, blocks=seen_specs(sight.look(named_colors(reading))))
        planning = scene_matters(reading.filter_kind, seen.blocks, world)
        try:
            grounding, planning = _ground(reading, concepts, seen, at, planning, executor)
        except CannotBeDoneError:
            record(env, None, (), world)
            raise
        t2 = time.perf_counter()
        if planning:
            refs = tuple(i for f in grounding.references for i in f.block_ids)
            config = GoalConfig(
                world=world,
                seed=seed,
                workspace=robot.region if robot is not None else None,
                grounding=planner_grounding,
                neural_dir=neural_dir,
            )
            execution = sighted_goal(
                sight, env, initial, grounding.goal, concepts, config, at is not None, refs, png
            )
        else:
            execution = sighted_teleport(sight, env, initial, grounding.goal, world, png)
    return _checked(reading, concepts, grounding, execution, (*times, t2), sight)
