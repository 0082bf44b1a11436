"""Physically simulated demonstrations: a random scene, a program executed in PyBullet, keyframes.

Flow (as in `spg.demos.synthetic.lattice_demo`, but with real physics): footprint on the lattice
-> head start -> scatter the structure's blocks (plus a few spare) and distractors of other
colours in random order -> execute the call through a SimBuilder -> one settled, observed (and
rendered) keyframe after every placement.
"""

from __future__ import annotations

import zlib
from pathlib import Path
from typing import Callable, Mapping, Sequence

import numpy as np

from spg.concepts import paper_concepts
from spg.core.errors import SpgError
from spg.core.types import BlockSpec, ExecutionTrace, Vec3
from spg.demos.images_schema import OBSERVATIONS, images_only, save_images_demonstration
from spg.demos.noise import NoiseConfig, choose_wrong_placement
from spg.demos.recording import PlaceCallback, assemble_demonstration, record_episode, structure_drift
from spg.demos.schema import save_demonstration
from spg.demos.synthetic import footprint
from spg.ground.demonstration import Demonstration, GeneratorInfo, TaskSpec
from spg.lang import ConceptDef, ExecutionError, Interpreter, parse_call, parse_program
from spg.lang.builder import PlaceOutcome
from spg.sketch.phrasing import instruction_for
from spg.world.config import COLORS, RGBA, SHAPES, WorldConfig
from spg.world.scenes import SceneError, choose_start, distractor_kinds, scatter_blocks
from spg.world.sim_builder import SimBuilder
from spg.world.tabletop import TabletopEnv

SizeArg = int | tuple[int, ...]


class GenerationError(SpgError):
    """A demonstration cannot be generated (program fails, structure falls, scene does not fit)."""


class _MisplacingBuilder(SimBuilder):
    """A SimBuilder that puts the block of one placement step into another cell (wrong-placement noise)."""

    def __init__(
        self,
        env: TabletopEnv,
        start: Vec3,
        on_place: Callable[[int, PlaceOutcome], None],
        step: int,
        target: Vec3,
    ) -> None:
        super().__init__(env, start, on_place)
        self._step, self._target, self._count = step, target, 0

    def place(self, obj_id: int, at: Vec3) -> PlaceOutcome:
        """Place as asked, except at the chosen step."""
        k, self._count = self._count, self._count + 1
        return super().place(obj_id, self._target if k == self._step else at)


def program_closure(concepts: Mapping[str, ConceptDef], name: str) -> str:
    """Source of a concept and every concept it (transitively) calls, callees first."""
    order: list[str] = []
    seen: set[str] = set()

    def visit(n: str) -> None:
        """Append n after its callees (depth first; recursion-safe)."""
        if n in seen or n not in concepts:
            return
        seen.add(n)
        for callee in sorted(concepts[n].calls()):
            visit(callee)
        order.append(n)

    visit(name)
    return "\n\n\n".join(concepts[n].source for n in order)


def _lay_out(
    rng: np.random.Generator,
    config: WorldConfig,
    task: TaskSpec,
    occupied: Sequence[tuple[int, int, int]],
    needed: int,
    n_distractors: int,
    spare: int | None,
) -> tuple[Vec3, tuple[BlockSpec, ...]]:
    """Head start and blocks: `needed` (+ spare) of the task's kind, distractors of other colours, shuffled."""
    e = config.edge
    try:
        start = choose_start(rng, config, occupied)
        keep_out = [(start[0] + c[0] * e, start[1] + c[1] * e, 0.0) for c in occupied]
        extra = int(rng.integers(0, 3)) if spare is None else spare
        kinds = [(task.color, task.shape)] * (needed + extra)
        kinds += distractor_kinds(rng, n_distractors, (task.color, task.shape))
        order = rng.permutation(len(kinds))
        return start, scatter_blocks(rng, config, [kinds[i] for i in order], keep_out)
    except SceneError as err:
        raise GenerationError(f"{task.call_text()}: {err}") from None


def generate_demonstration(
    concepts: Mapping[str, ConceptDef],
    task: TaskSpec,
    seed: int,
    config: WorldConfig = WorldConfig(),
    n_distractors: int = 6,
    program_name: str | None = None,
    instruction_name: str | None = None,
    render: bool = True,
    noise: NoiseConfig = NoiseConfig(),
    image_dir: Path | None = None,
    env: TabletopEnv | None = None,
    spare: int | None = None,
) -> Demonstration:
    """Simulate one demonstration of `task` (the program `program_name`, default task.concept).

    The instruction names `instruction_name` (default task.concept). Keyframes are rendered and
    written to `image_dir` when `render` is true and `image_dir` is given.
    """
    rng = np.random.default_rng(seed)
    e, program = config.edge, program_name or task.concept
    if program not in concepts:
        raise GenerationError(f"unknown concept {program!r}")
    call = task.call_text(program)
    try:
        cells = footprint(concepts, task, e, program)
    except ExecutionError as err:
        raise GenerationError(f"{call}: {err}") from None
    if not cells:
        raise GenerationError(f"{call} places no block: nothing to demonstrate")
    wrong = choose_wrong_placement(cells, rng) if noise.wrong_placement else None
    start, blocks = _lay_out(
        rng, config, task, cells + ([wrong[1]] if wrong else []), len(cells), n_distractors, spare
    )
    instruction = instruction_for(
        TaskSpec(instruction_name or task.concept, task.sizes, task.color, task.shape), rng
    )

    sim = env if env is not None else TabletopEnv(config)
    trace = ExecutionTrace((), ())
    try:

        def drive(on_place: PlaceCallback) -> None:
            """Execute the call through a SimBuilder; every placement must stand."""
            nonlocal trace
            if wrong is None:
                builder: SimBuilder = SimBuilder(sim, start, on_place)
            else:
                c = wrong[1]
                builder = _MisplacingBuilder(
                    sim,
                    start,
                    on_place,
                    wrong[0],
                    (start[0] + c[0] * e, start[1] + c[1] * e, start[2] + c[2] * e),
                )
            try:
                trace = Interpreter(concepts, builder).run(parse_call(call, concepts))
            except ExecutionError as err:
                raise GenerationError(f"{call}: {err}") from None
            for i, p in enumerate(trace.placements):
                if not p.supported:
                    raise GenerationError(
                        f"{call}: placement {i + 1} (block {p.object_id}) {p.reason}; "
                        "the program does not build a standing structure"
                    )
            drift = structure_drift(sim)
            if drift is not None:
                raise GenerationError(
                    f"{call}: the finished structure does not stand (a block moved {drift:.3f} m)"
                )

        recording = record_episode(sim, seed, blocks, render and image_dir is not None, drive)
        notes = []
        if wrong is not None:
            notes.append(
                f"wrong_placement(step={wrong[0]}, object={recording.placed[wrong[0]]}, cell={list(wrong[1])})"
            )
        info = GeneratorInfo(
            program_closure(concepts, program), call, tuple(p.final for p in trace.placements)
        )
        return assemble_demonstration(
            sim, recording, instruction, start, seed, info, image_dir, noise, rng, notes
        )
    finally:
        if env is None:
            sim.close()


def concepts_with_program(program_text: str | None, source: str = "<program>") -> dict[str, ConceptDef]:
    """The paper's concepts, with the concepts of a user program file added (or overriding)."""
    concepts = paper_concepts()
    if program_text is not None:
        concepts.update(
            {d.name: d for d in parse_program(program_text, source=source, known_concepts=concepts)}
        )
    return concepts


LEARNING_SEED_LIMIT = 10**9  # learning seeds stay below; evaluation seeds (spg.eval.tasks) start here


def derive_seed(seed: int, concept: str, sizes: tuple[int, ...], k: int) -> int:
    """A per-demonstration seed in [0, LEARNING_SEED_LIMIT) from the set's seed, the concept, its
    sizes and the demonstration's index."""
    ss = np.random.SeedSequence([seed, zlib.crc32(concept.encode()), *sizes, k])
    return int(ss.generate_state(1, np.uint64)[0] % LEARNING_SEED_LIMIT)


def size_label(sizes: tuple[int, ...]) -> str:
    """Folder label of a size argument tuple: 4, or 3x4 for two sizes."""
    return "x".join(str(s) for s in sizes)


def _size_tuple(size: SizeArg, concept: ConceptDef) -> tuple[int, ...]:
    """The size arguments as a tuple matching the concept's size parameters."""
    sizes = (size,) if isinstance(size, int) else tuple(size)
    want = len(concept.size_params)
    if len(sizes) != want:
        names = ", ".join(concept.size_params)
        raise GenerationError(
            f"{concept.name} takes {want} size argument(s) ({names}); got {size_label(sizes)}"
        )
    return sizes


def _clear_old_images(folder: Path) -> None:
    """Remove keyframe PNGs left by an earlier demonstration in the same folder."""
    for old in folder.glob("keyframe_*_*.png"):
        old.unlink()


def write_demo_set(
    concept: str,
    program_text: str | None,
    rename: str | None,
    sizes: Sequence[SizeArg],
    count: int,
    seed: int,
    out_dir: Path,
    config: WorldConfig = WorldConfig(),
    n_distractors: int | None = None,
    render: bool = True,
    noise: NoiseConfig = NoiseConfig(),
    program_source: str = "<program>",
    on_demo: Callable[[Path], None] | None = None,
    observations: str = "scene",
    color: str | None = None,
    shape: str | None = None,
) -> list[Path]:
    """Write out_dir/<name>_<size>_<k>/demo.json (+ images) for every size and k < count; the JSON paths.

    `concept` is the program to execute (a paper concept, or one defined in `program_text`);
    `rename` is the name the instructions and folders use instead (Dataset II: rewot).
    Distractors: `n_distractors`, or 3-8 at random per demonstration.
    `observations`: "scene" (keyframes hold the simulator's objects) or "images" (only RGB-D and
    the camera; see spg.demos.images_schema). `color`: the colour of the structure's blocks
    (any known colour, held-out ones such as chocolate included); default one at random.
    `shape`: the shape of the structure's blocks; default one at random.
    """
    if observations not in OBSERVATIONS:
        raise GenerationError(
            f"unknown observations {observations!r} (expected one of: {', '.join(OBSERVATIONS)})"
        )
    if observations == "images" and not render:
        raise GenerationError("images-only demonstrations need rendered keyframes (do not turn images off)")
    if color is not None and color not in RGBA:
        raise GenerationError(f"unknown colour {color!r} (known: {', '.join(RGBA)})")
    if shape is not None and shape not in SHAPES:
        raise GenerationError(f"unknown shape {shape!r} (known: {', '.join(SHAPES)})")
    concepts = concepts_with_program(program_text, program_source)
    if concept not in concepts:
        mine = (
            sorted(d.name for d in parse_program(program_text, program_source, concepts))
            if program_text
            else []
        )
        hint = f" ({program_source} defines: {', '.join(mine)})" if mine else ""
        raise GenerationError(f"unknown concept {concept!r}{hint}")
    if count < 1:
        raise GenerationError("count must be at least 1")
    name = rename or concept
    out: list[Path] = []
    with TabletopEnv(config) as env:
        for size in sizes:
            sz = _size_tuple(size, concepts[concept])
            for k in range(count):
                demo_seed = derive_seed(seed, concept, sz, k)
                pick = np.random.default_rng([demo_seed, 1])
                drawn = COLORS[int(pick.integers(len(COLORS)))], SHAPES[int(pick.integers(len(SHAPES)))]
                task = TaskSpec(concept, sz, color or drawn[0], shape or drawn[1])
                distractors = int(pick.integers(3, 9)) if n_distractors is None else n_distractors
                folder = out_dir / f"{name}_{size_label(sz)}_{k}"
                folder.mkdir(parents=True, exist_ok=True)
                _clear_old_images(folder)
                demo = generate_demonstration(
                    concepts,
                    task,
                    demo_seed,
                    config,
                    distractors,
                    instruction_name=name,
                    render=render,
                    noise=noise,
                    image_dir=folder if render else None,
                    env=env,
                )
                if observations == "images":
                    out.append(
                        save_images_demonstration(images_only(demo, config.camera), folder / "demo.json")
                    )
                else:
                    out.append(save_demonstration(demo, folder / "demo.json"))
                if on_demo is not None:
                    on_demo(out[-1])
    return out
