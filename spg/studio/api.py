"""What the studio can do, as plain functions on JSON-shaped data: the JSON API behind the page.

Every request body is validated with pydantic (a bad field is a BadInputError naming it); every
answer is a JSON-ready dict. The HTTP layer (`spg.studio.server`) only routes to these.

- `world()`: the table, the block edge, colours (RGBA) and shapes, the camera.
- `save_demo(body)`: `{"instruction", "placements": [{"cell": [x, y, z], "color", "shape"}],
  "seed"?}` -> a demonstration folder, recorded exactly as `spg demos record` does.
- `demos()`: the saved demonstrations, per concept.
- `learn(body)`: `{"concept"}` -> learn it from its saved demonstrations into the library
  (written atomically); the program.
- `library()`: every concept of the library with its source.
- `run(body)`: `{"instruction", "seed"?}` -> follow the instruction with the agent of `spg do`
  (`spg.agent`: read it, solve its constraints with Z3, build it in PyBullet in a seeded random
  scene, re-check every constraint on the final scene); the RESULT.json of `spg do`, which the
  page replays. The agent's errors keep their meaning: bad input, unknown concept, cannot be done.
"""

from __future__ import annotations

import threading
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from spg.agent.agent import do_instruction, missing_concepts, surroundings_for, unknown_concept_error
from spg.agent.reading import read_instruction as read_agent_instruction
from spg.core.errors import BadInputError
from spg.demos.cells_file import Placements
from spg.demos.record import read_instruction, write_hand_demo
from spg.demos.schema import describe_error, load_demonstration
from spg.library import Library, load_library, save_library
from spg.library.learner import LearnConfig, find_demo_files, learn_concept
from spg.world.config import COLORS, HELD_OUT_COLORS, RGBA, SHAPES, WorldConfig

Json = dict[str, Any]


class _Body(BaseModel):
    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)


class PlacementBody(_Body):
    """One block a person placed: its cell (from the head's start) and the kind they picked."""

    cell: list[int] = Field(min_length=3, max_length=3)
    color: str
    shape: str


class SaveBody(_Body):
    """POST /api/demos."""

    instruction: str
    placements: list[PlacementBody] = Field(min_length=1)
    seed: int | None = None


class LearnBody(_Body):
    """POST /api/learn."""

    concept: str


class RunBody(_Body):
    """POST /api/run."""

    instruction: str
    seed: int = 0


def parse_body(model: type[_Body], data: Any, what: str) -> Any:
    """Validate a request body; BadInputError names the field."""
    try:
        return model.model_validate(data)
    except ValidationError as err:
        field_name, message = describe_error(err.errors(include_url=False)[0])
        raise BadInputError(f"{what}: {field_name + ': ' if field_name else ''}{message}") from None


@dataclass(frozen=True)
class StudioConfig:
    """Where the studio keeps its work and how it learns.

    workspace: folder of the saved demonstrations (`demos/<concept>/<concept>_<n>/`).
    library: the library file learned into and executed from.
    learn: the learner's configuration (planner, threshold).
    world: the tabletop.
    distractors: other blocks scattered in each recorded scene (a run's scene is the agent's).
    """

    workspace: Path
    library: Path
    learn: Callable[[], LearnConfig] = field(default=LearnConfig)
    world: WorldConfig = WorldConfig()
    distractors: int = 6


class Studio:
    """The studio's state on disk (demonstrations, library) and its operations; thread-safe."""

    def __init__(self, config: StudioConfig) -> None:
        self.config = config
        self._lock = threading.Lock()
        self._learn_config: LearnConfig | None = None

    @property
    def demo_root(self) -> Path:
        """The folder holding one sub-folder per concept."""
        return self.config.workspace / "demos"

    def world(self) -> Json:
        """The tabletop as the page draws it (metres; x right, y back, z up)."""
        w = self.config.world
        colors = [*COLORS, *HELD_OUT_COLORS]
        return {
            "edge": w.edge,
            "table_half": [w.table_half_x, w.table_half_y],
            "colors": {c: list(RGBA[c]) for c in colors},
            "shapes": list(SHAPES),
            "camera": {"eye": list(w.camera.eye), "target": list(w.camera.target), "fov": w.camera.fov_deg},
        }

    def save_demo(self, data: Any) -> Json:
        """Record the placements as a demonstration (same files as `spg demos record`)."""
        body: SaveBody = parse_body(SaveBody, data, "POST /api/demos")
        sketch = read_instruction(body.instruction)
        with self._lock:
            folder = self.demo_root / sketch.concept
            k = 1
            while (folder / f"{sketch.concept}_{k}").exists():
                k += 1
            out = folder / f"{sketch.concept}_{k}"
            seed = body.seed if body.seed is not None else k
            cells = tuple((p.cell[0], p.cell[1], p.cell[2]) for p in body.placements)
            path = write_hand_demo(
                body.instruction,
                Placements(cells),
                out,
                seed=seed,
                at=(0.0, 0.0),
                config=self.config.world,
                kinds=[(p.color, p.shape) for p in body.placements],
                n_distractors=self.config.distractors,
                source="placements",
            )
        return {
            "path": str(path),
            "concept": sketch.concept,
            "placements": len(cells),
            "demos": self._count(folder),
        }

    def _count(self, folder: Path) -> int:
        """How many demonstrations a concept folder holds."""
        return len(list(folder.glob("*/demo.json"))) if folder.is_dir() else 0

    def demos(self) -> Json:
        """The saved demonstrations per concept: their instruction and folder."""
        out: dict[str, list[Json]] = {}
        if self.demo_root.is_dir():
            for f in sorted(self.demo_root.glob("*/*/demo.json")):
                demo = load_demonstration(f, check_images=False)
                out.setdefault(f.parent.parent.name, []).append(
                    {"path": str(f), "instruction": demo.instruction, "placements": len(demo.keyframes) - 1}
                )
        return {"concepts": out}

    def _learner(self) -> LearnConfig:
        """The learn configuration (made on first use: the neural modules load then)."""
        if self._learn_config is None:
            self._learn_config = self.config.learn()
        return self._learn_config

    def _load_library(self) -> Library:
        """The library file (empty when it does not exist yet)."""
        return load_library(self.config.library, missing_ok=True)

    def learn(self, data: Any) -> Json:
        """Learn a concept from its saved demonstrations; the library is written atomically."""
        body: LearnBody = parse_body(LearnBody, data, "POST /api/learn")
        folder = self.demo_root / body.concept
        if not body.concept or "/" in body.concept or body.concept.startswith(".") or not folder.is_dir():
            raise BadInputError(f"POST /api/learn: concept: no saved demonstrations of {body.concept!r}")
        with self._lock:
            files = find_demo_files([folder])
            outcome = learn_concept(
                [load_demonstration(f) for f in files],
                self._load_library(),
                self._learner(),
                [str(f) for f in files],
            )
            save_library(self._load_library().with_entry(outcome.entry), self.config.library)
        return {
            "concept": outcome.entry.name,
            "source": outcome.entry.concept.source,
            "score": outcome.score,
            "seconds": outcome.seconds,
            "demos": [str(f) for f in files],
            "library": str(self.config.library),
        }

    def library(self) -> Json:
        """Every concept of the library with its source."""
        lib = self._load_library()
        return {
            "library": str(self.config.library),
            "concepts": {e.name: e.concept.source for e in lib.entries},
        }

    def run(self, data: Any) -> Json:
        """Follow an instruction with the agent of `spg do` in a seeded random scene; its RESULT.json.

        Raises what the agent raises before anything moves: InstructionError (bad input),
        UnknownConceptError (the library lacks a concept; the agent's message) or
        CannotBeDoneError (unsatisfiable, too few blocks, no room). A run that executed but failed
        a check answers its RESULT.json with `error` set, as `spg do` writes it.
        """
        body: RunBody = parse_body(RunBody, data, "POST /api/run")
        reading = read_agent_instruction(body.instruction)
        concepts = self._load_library().concepts()
        library_name = str(self.config.library)
        missing = missing_concepts(reading, concepts)
        if missing:  # before a scene is laid out for a concept that is not there
            raise unknown_concept_error(missing, library_name, body.instruction)
        surroundings = surroundings_for(reading, concepts, body.seed, self.config.world)
        outcome = do_instruction(reading, concepts, surroundings, seed=body.seed, library_name=library_name)
        return outcome.result(body.seed)
