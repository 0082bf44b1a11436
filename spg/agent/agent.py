"""The agent of `spg do`: read an instruction, ground it in the scene, execute, re-check (paper §5, Q4)."""

from __future__ import annotations

import dataclasses
import functools
import time
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Any, Callable, Mapping, Sequence

from spg.agent.checker import Check, check_scene
from spg.agent.executors import EXECUTORS, Execution, teleport_executor
from spg.agent.goal_bridge import goal_executor, scene_matters
from spg.agent.reading import Reading, read_instruction
from spg.agent.result import result_json
from spg.agent.scene_gen import random_scene
from spg.agent.slot_assignment import Grounding, ground
from spg.core.errors import BadInputError, CannotBeDoneError, UnknownConceptError
from spg.core.types import BlockSpec, Vec3
from spg.demos.episode import Region
from spg.lang import ConceptDef
from spg.world.config import WorldConfig
from spg.world.scenes import SceneError

if TYPE_CHECKING:
    from spg.perception.scene_blocks import PerceivedScene
    from spg.robot.registry import Robot

Perceive = Callable[[Sequence[BlockSpec], WorldConfig], "PerceivedScene"]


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
    perceived: PerceivedScene | None = None

    @property
    def ok(self) -> bool:
        """Executed without error and every check satisfied."""
        return not self.error

    def result(self, seed: int) -> dict[str, Any]:
        """The RESULT.json dict."""
        data = result_json(self.grounding, self.execution, self.checks, seed, self.error)
        if self.perceived is not None:
            data["perceived"] = self.perceived.to_json()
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
    perceive: Perceive | None = None,
    robot: Robot | None = None,
) -> DoOutcome:
    """Follow one instruction in a scene (a seeded random one if None).

    Raises InstructionError (exit 2), UnknownConceptError (3) or CannotBeDoneError (4) before
    anything moves. at: the head start's table cell centre (m); executor: a name in EXECUTORS;
    png: a close-up picture of the final scene; robot: what places the blocks in physics
    (spg.robot.registry; its region bounds a random scene), for the teleport executor.
    perceive: when given (`--perception`), the blocks the agent reasons over (slot assignment,
    planning) are what it returns for the scene's blocks (e.g. `perceive_blocks` of
    spg.perception.scene_blocks: detection and grounding of the rendered initial scene);
    execution and the checks stay on the simulator's ground truth.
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
    perceived = perceive(surroundings.blocks, world) if perceive is not None else None
    seen = perceived.blocks if perceived is not None else surroundings.blocks
    planning = executor == "teleport" and scene_matters(reading.filter_kind, seen, world)
    try:
        grounding = ground(reading, concepts, seen, world, at, surroundings.start, planning)
    except CannotBeDoneError as err:
        if planning or executor != "teleport" or at is None or "taken by block" not in str(err):
            raise
        planning = True  # the --at cells are taken: goal-conditioned planning clears them
        grounding = ground(reading, concepts, seen, world, at, surroundings.start, True)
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
    if execution.goal is not None:
        grounding = dataclasses.replace(grounding, goal=execution.goal)
    t3 = time.perf_counter()
    goal = grounding.goal
    checks = check_scene(
        execution.final,
        concepts,
        reading.concept,
        grounding.sizes,
        goal.start,
        goal.edge,
        reading.filter_kind,
        reading.constraints,
        grounding.structure_text,
    )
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
    return DoOutcome(reading, grounding, execution, checks, timings, error, perceived)
