"""Acting on what the camera sees, and seeing what the acting did: the closed loop of `--perception`.

`PerceivedWorld` holds the agent's state (spg.perception.scene_state) over one TabletopEnv.
To move a perceived block it asks the physics what lies at the block's *perceived* centre (a
gripper closing there: `TabletopEnv.block_body_at`), and moves that body; the world is never
asked which body a detection is. After every placement it looks again: the moved block is
expected at its target, every other block where it was. A block the agent placed that the new
image does not show at its target was knocked or slipped: it is looked for among the blocks the
image shows where no block was expected (the most alike in colour and shape), and put back (a
repair, at most `repairs` per block). The reads of truth that acting needs (the gripper, the
world's own bookkeeping while a block moves) are inside `spg.world.truth.ground_truth`.

`disturb(env, k)`: a test hook called after the k-th placement (1-based), before looking:
the world, not the agent (e.g. `nudge_last`, which pushes the last placed block off).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any, Callable

from spg.core.types import Scene, Vec3
from spg.lang.builder import PlaceOutcome
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_net import Grounder
from spg.perception.scene_state import PerceivedBlock, as_scene, likeness, observe, track
from spg.world.config import CameraConfig
from spg.world.tabletop import TabletopEnv
from spg.world.truth import ground_truth

Disturb = Callable[[TabletopEnv, int], None]

AT_TARGET = 0.25
"""A placed block perceived within this many edges of its target is where the plan put it."""


@dataclass(frozen=True)
class Act:
    """One pick-and-place: which perceived block, from its perceived centre, the body found there."""

    block: int
    source: Vec3
    body: int | None
    target: Vec3
    final: Vec3
    supported: bool
    reason: str = ""
    repair: bool = False

    def to_json(self) -> dict[str, Any]:
        """The RESULT.json `moves` entry (SPEC §11): `from` the perceived centre, `body` the one found."""
        return {
            "object_id": self.block,
            "from": list(self.source),
            "to": list(self.target),
            "body": self.body,
            "final": list(self.final),
            "repair": self.repair,
        }


@dataclass
class Repair:
    """A block found away from where the agent put it, and whether putting it back worked."""

    block: int
    target: Vec3
    seen_at: Vec3 | None
    fixed: bool
    after_placement: int

    def to_json(self) -> dict[str, Any]:
        """For RESULT.json `repairs`."""
        return {
            "object_id": self.block,
            "target": list(self.target),
            "seen_at": None if self.seen_at is None else list(self.seen_at),
            "fixed": self.fixed,
            "after_placement": self.after_placement,
        }


@dataclass
class PerceivedWorld:
    """The agent's perceived state over `env`, and placing its blocks by what lies at their perceived centres."""

    env: TabletopEnv
    grounder: Grounder
    detector: DetectorConfig = DetectorConfig()
    disturb: Disturb | None = None
    repairs: int = 2
    initial: tuple[PerceivedBlock, ...] = ()
    state: tuple[PerceivedBlock, ...] = ()
    targets: dict[int, Vec3] = field(default_factory=dict)
    acts: list[Act] = field(default_factory=list)
    repaired: list[Repair] = field(default_factory=list)
    placements: int = 0
    named: frozenset[str] = frozenset()
    cameras: tuple[CameraConfig, ...] = ()
    """The views it looks with (spg.perception.views; empty: the world's camera)."""

    def look(self, named: frozenset[str] = frozenset()) -> tuple[PerceivedBlock, ...]:
        """The first observation of the scene: the state, and `initial`.

        named: the instruction's colour words (a block is of one when sure: PerceivedBlock.color)."""
        self.named = named
        self.state = self.initial = observe(self.env, self.grounder, self.detector, self.cameras, named)
        self.targets = {}
        return self.state

    def block(self, block_id: int) -> PerceivedBlock:
        """The perceived block with this id."""
        for b in self.state:
            if b.id == block_id:
                return b
        raise KeyError(f"no perceived block {block_id}")

    def unplaced(self) -> tuple[PerceivedBlock, ...]:
        """The perceived blocks the agent has not placed, in state order."""
        return tuple(b for b in self.state if b.id not in self.targets)

    def _carry(self, block: PerceivedBlock, target: Vec3, repair: bool) -> Act:
        """The gripper closes at the block's perceived centre and brings what it holds to `target`."""
        env = self.env
        with ground_truth("gripper: the body at the perceived centre, carried to the target"):
            body = env.block_body_at(block.position)
            if body is None:
                return Act(block.id, block.position, None, target, block.position, False, "nothing there")
            aim = getattr(env.placer, "aim", None)  # an arm grasps at the perceived pose (spg.robot)
            if aim is not None:
                aim(block.position, block.yaw)
            out = env.place(env.object_of(body), target)
        return Act(block.id, block.position, body, target, out.final, out.supported, out.reason, repair)

    def place(self, block_id: int, target: Vec3) -> PlaceOutcome:
        """Place a perceived block at `target`, look again, repair what moved; the outcome as perceived.

        `final` is where the new image shows the block; it stands when it is seen at its target
        and every block placed before is seen at its own (after repairs).
        """
        block = self.block(block_id)
        act = self._carry(block, target, repair=False)
        self.acts.append(act)
        if act.body is None:
            return PlaceOutcome(
                block.position, False, f"no block found at its perceived centre {block.position}"
            )
        self.targets[block_id] = target
        self.placements += 1
        if self.disturb is not None:
            with ground_truth("test hook: the world disturbs the scene"):
                self.disturb(self.env, self.placements)
        self._relook({block_id: target})
        self._repair()
        now = self.block(block_id)
        e = self.env.config.edge
        off = [i for i, t in self.targets.items() if not self._at(i, t)]
        if block_id in off:
            miss = math.dist(now.position, target)
            return PlaceOutcome(now.position, False, f"not seen at its target ({miss:.3f} m away)")
        if off:
            return PlaceOutcome(
                now.position, False, "placed block(s) not where put: " + ", ".join(map(str, off))
            )
        del e
        return PlaceOutcome(now.position, True, "")

    def _at(self, block_id: int, target: Vec3) -> bool:
        b = self.block(block_id)
        return b.seen and math.dist(b.position, target) <= AT_TARGET * self.env.config.edge

    def _relook(self, expected: dict[int, Vec3]) -> None:
        """Observe again and follow the state into it (placed blocks expected at their targets)."""
        seen = observe(self.env, self.grounder, self.detector, self.cameras, self.named)
        self.state = track(self.state, seen, self.env.config.edge, {**self.targets, **expected})

    def _repair(self) -> None:
        """Put back, in placement order, every placed block the image does not show at its target."""
        for block_id, target in list(self.targets.items()):
            tries = 0
            while not self._at(block_id, target) and tries < self.repairs:
                tries += 1
                lost = self.block(block_id)
                found = self._find(lost)
                if found is None:
                    self.repaired.append(Repair(block_id, target, None, False, self.placements))
                    break
                act = self._carry(found, target, repair=True)
                self.acts.append(act)
                # the block seen elsewhere is the one that left: it takes the lost block's id
                self.state = tuple(b for b in self.state if b.id != found.id)
                self.state = tuple(
                    PerceivedBlock(
                        b.id,
                        found.position,
                        found.yaw,
                        b.p_color,
                        b.p_shape,
                        b.votes,
                        True,
                        b.named,
                        b.covered,
                    )
                    if b.id == block_id
                    else b
                    for b in self.state
                )
                self._relook({})
                self.repaired.append(
                    Repair(block_id, target, found.position, self._at(block_id, target), self.placements)
                )

    def _find(self, lost: PerceivedBlock) -> PerceivedBlock | None:
        """Where a block that left its place is now: a newcomer of the image most alike it."""
        known = {b.id for b in self.initial} | set(self.targets)
        newcomers = [b for b in self.state if b.id not in known and b.seen and b.votes > 0]
        moved = [
            b
            for b in self.state
            if b.id in {i.id for i in self.initial}
            and b.id not in self.targets
            and b.seen
            and math.dist(b.position, next(i.position for i in self.initial if i.id == b.id))
            > 0.5 * self.env.config.edge
        ]
        pool = newcomers + moved
        if not pool:
            return None
        return max(pool, key=lambda b: likeness(b, lost))

    def moves_json(self) -> list[dict[str, Any]]:
        """Every act as a RESULT.json `moves` entry."""
        return [a.to_json() for a in self.acts]

    def scene(self) -> Scene:
        """The perceived state now, as a Scene (most probable words, boxes from the perceived poses)."""
        return as_scene(self.state, self.env.config.camera, self.env.config.edge)

    def extra_json(self) -> dict[str, Any]:
        """RESULT.json beside `perceived` and `moves`: the final perceived state, the repairs."""
        return {
            "perceived_final": [b.to_json() for b in self.state],
            "repairs": [r.to_json() for r in self.repaired],
            # what the camera cannot see: blocks known only because one stands on them (no pixel of
            # their own: they read no word), and blocks of the state the last image did not show
            "perceived_hidden": {
                "inferred_under_others": [b.id for b in self.initial if b.votes == 0],
                "not_seen_last": [b.id for b in self.state if not b.seen],
            },
        }


def nudge_last(after: int, distance: float = 2.5) -> Disturb:
    """A Disturb that, after the `after`-th placement, pushes the block just placed `distance` edges
    sideways onto the table (to the first free spot on the +x, -x, -y, +y side): a knocked block."""

    def disturb(env: TabletopEnv, k: int) -> None:
        if k != after or not env.placed:
            return
        oid, e = env.placed[-1], env.config.edge
        x, y, _z = env.position(oid)
        for dx, dy in ((1, 0), (-1, 0), (0, -1), (0, 1)):
            spot = (x + dx * distance * e, y + dy * distance * e, e / 2)
            if (
                env.block_body_at(spot, 0.6 * e) is None
                and abs(spot[0]) < env.config.table_half_x - e
                and abs(spot[1]) < env.config.table_half_y - e
            ):
                env.teleport(oid, (spot[0], spot[1], spot[2] + env.physics.drop_gap))
                env.settle()
                return

    return disturb


def sight_of(
    grounder: Grounder,
    detector: DetectorConfig = DetectorConfig(),
    disturb: Disturb | None = None,
    cameras: tuple[CameraConfig, ...] = (),
) -> Callable[[TabletopEnv], PerceivedWorld]:
    """The `perceive` hook of `spg do --perception`: a PerceivedWorld over the agent's environment."""
    return lambda env: PerceivedWorld(env, grounder, detector, disturb, cameras=cameras)
