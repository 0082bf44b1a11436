"""The goal planner's vocabulary: slots, goals, relations, planned and executed moves.

A goal is what executing a concept's program leaves on an empty lattice: one *slot* per
placed block, with the lattice cell it fills (relative to the head's start) and the attributes
it asks for ("red cube", "any dice"). Blocks of the same attributes are interchangeable, so the
goal names slots, not blocks; `spg.goal.matching` decides which block fills which slot.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, NamedTuple

from spg.core.types import Direction, Vec3
from spg.lang.interpreter import ANY_WORDS
from spg.world.config import WorldConfig, block_noun

Cell = tuple[int, int, int]


class Relation(NamedTuple):
    """Block `a` lies one step in `direction` of block `b` (paper: the relation (a, b, direction)).

    Only the canonical directions right, back and top are stored: (left, a, b) is (right, b, a).
    """

    direction: Direction
    a: int
    b: int

    def __str__(self) -> str:
        return f"{self.direction.value}({self.a}, {self.b})"


@dataclass(frozen=True)
class Slot:
    """One block the goal structure needs.

    index: position in the program's placement order (0 = first placed).
    cell: lattice cell (x right, y back, z up), in block edges, relative to the head's start.
    color, shape: the attributes asked for; "any" accepts every value.
    """

    index: int
    cell: Cell
    color: str = "any"
    shape: str = "any"

    def accepts(self, color: str, shape: str) -> bool:
        """Whether a block of these attributes can fill the slot."""

        def ok(value: str, want: str) -> bool:
            return want in ANY_WORDS or value == want or (want == "die" and value == "dice")

        return ok(color, self.color) and ok(shape, self.shape)

    @property
    def wanted(self) -> str:
        """The attributes in words, e.g. "red cube", "block"."""
        words = [w for w in (self.color, self.shape) if w not in ANY_WORDS]
        return " ".join(words) if words else "block"

    def wanted_count(self, n: int) -> str:
        """n blocks of these attributes in words: "1 red cube", "4 red cubes", "2 dice", "3 red blocks"."""
        noun = block_noun(None if self.shape in ANY_WORDS else self.shape, plural=n != 1)
        colour = [] if self.color in ANY_WORDS else [self.color]
        return " ".join([str(n), *colour, noun])


@dataclass(frozen=True)
class Goal:
    """The expected final structure.

    slots: the blocks it needs, in placement order.
    anchor: world position (m) of the head's start cell; None = relational (the structure may
        stand anywhere), else the first slot is pinned at anchor + cell * edge (`--at X,Y`).
    assignment: slot index -> object id pairs fixed by the caller (e.g. a constraint solver);
        slots left out are matched by `spg.goal.matching`.
    description: the call the goal came from, for messages.
    keep_still: ids of blocks that must not move (e.g. a structure the instruction refers to).
    """

    slots: tuple[Slot, ...]
    anchor: Vec3 | None = None
    assignment: tuple[tuple[int, int], ...] = ()
    description: str = ""
    keep_still: tuple[int, ...] = ()


@dataclass(frozen=True)
class GoalConfig:
    """How the planner runs.

    world: block edge (m), table extent, camera (the boxes of the scene graph).
    grounding: name in `spg.goal.free_cells.GROUNDINGS`: "analytic" or "neural" (the pre-trained
        on-table classifier and VAE from `neural_dir`, default $SPG_NEURAL_DIR).
    heuristic: name in `spg.goal.search.HEURISTICS`: "missing-relations" (the paper's) or
        "admissible" (a matching lower bound: with greedy_pruning=False the plan is optimal).
    greedy_pruning: keep only the move(rel, a, b) that lower the missing-relation count.
    iou_threshold: scene-graph relation threshold on the depth-aware box IoU (paper: 0.75).
    max_expansions: search budget per candidate placement.
    max_placements: how many candidate placements of a relational goal are planned.
    seed: seeds the place-random samples.
    workspace: where a robot arm reaches, `workspace(x, y)` for a block centre (m) (e.g.
        spg.robot.workspace.ReachRing); with one, no block is parked and no structure is begun
        outside it. None: the whole table (teleporting).
    """

    world: WorldConfig = WorldConfig()
    grounding: str = "analytic"
    neural_dir: Path | None = None
    heuristic: str = "missing-relations"
    greedy_pruning: bool = True
    iou_threshold: float = 0.75
    max_expansions: int = 20_000
    max_placements: int = 4
    seed: int = 0
    workspace: Callable[[float, float], bool] | None = None


@dataclass(frozen=True)
class PlannedMove:
    """One pick-and-place of the plan.

    object_id: the block moved. source, target: its centre before and after (m, world frame).
    kind: "move" (next to `reference` in `direction`), "place-random" (a free table spot) or
        "place-at" (the anchor cell of a pinned goal).
    words: the move in words, e.g. "take the red cube 2 off the tower".
    """

    object_id: int
    source: Vec3
    target: Vec3
    kind: str
    direction: Direction | None = None
    reference: int | None = None
    words: str = ""

    def to_json(self) -> dict[str, object]:
        """The RESULT.json entry: object_id, from, to."""
        return {"object_id": self.object_id, "from": list(self.source), "to": list(self.target)}


@dataclass(frozen=True)
class GoalPlan:
    """The planner's answer.

    moves: pick-and-places in execution order.
    assignment: slot index -> object id. reused: objects already in place, never moved.
    relations: the goal's scene-graph relations (over object ids). pins: object -> position.
    relevant: the relevant-object set O' (only these may move).
    placement: world position of the head's start cell the structure ended up anchored to.
    expansions: nodes expanded in all searches; seconds: planning wall time.
    """

    moves: tuple[PlannedMove, ...]
    assignment: tuple[tuple[int, int], ...]
    reused: tuple[int, ...]
    relations: tuple[Relation, ...]
    pins: tuple[tuple[int, Vec3], ...]
    relevant: tuple[int, ...]
    placement: Vec3 | None
    expansions: int
    seconds: float
    heuristic: str = "missing-relations"
    notes: tuple[str, ...] = field(default_factory=tuple)

    def words(self) -> str:
        """The plan in words, one move per clause."""
        if not self.moves:
            return "nothing to do: the goal already stands"
        return ", ".join(m.words for m in self.moves)
