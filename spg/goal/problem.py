"""The search problem of goal-conditioned planning, and the steps a search returns."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from spg.core.types import Direction, Vec3
from spg.goal.free_cells import Grounding
from spg.goal.types import Relation
from spg.world.geometry import Camera


@dataclass(frozen=True)
class Problem:
    """One search problem.

    ids: object ids (row order of the arrays). positions (n, 3, m), yaws (n,, rad): the start.
    movable: ids of the relevant set. goal: relations to reach. pins: (id, position) to reach.
    goal_objects: the blocks filling slots. reserved (m, 3): cells place-random keeps away from.
    edge: block edge (m). camera: for the boxes. threshold: relation IoU threshold.
    grounding: on-table check and place-random samples. park_pool (k, 3): candidate free spots.
    clear_cells (c, 3): cells that must end up empty (above the goal's columns).
    targets: goal block -> its cell (m) when the placement is known (kept blocks, a pin): moves then
        put a block into its own cell next to a block already in place; empty = fully relational.
    """

    ids: tuple[int, ...]
    positions: np.ndarray
    yaws: np.ndarray
    movable: frozenset[int]
    goal: frozenset[Relation]
    pins: tuple[tuple[int, Vec3], ...]
    goal_objects: frozenset[int]
    reserved: np.ndarray
    edge: float
    camera: Camera
    threshold: float
    grounding: Grounding
    park_pool: np.ndarray
    clear_cells: np.ndarray = field(default_factory=lambda: np.zeros((0, 3)))
    targets: dict[int, Vec3] = field(default_factory=dict)


@dataclass(frozen=True)
class Step:
    """One move found by the search: object, from, to, kind, and the move(rel, a, b) arguments."""

    object_id: int
    source: Vec3
    target: Vec3
    kind: str
    direction: Direction | None = None
    reference: int | None = None


@dataclass(frozen=True)
class SearchResult:
    """The steps in order, and the number of nodes expanded."""

    steps: tuple[Step, ...]
    expansions: int
