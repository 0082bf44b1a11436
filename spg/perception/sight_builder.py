"""A learned program executed over what the camera sees (`spg execute` / `spg eval` with `--perception`).

`SightAgent(env, grounder)` is both the interpreter's selector and the source of its builder:
the objects `filter` chooses among are the perceived blocks (their own ids), `filter(color,
shape)` is the grounding module's mask P(color) * P(shape) over their word probabilities,
`assign_head` reads a block's perceived centre, and `place` is `PerceivedWorld.place`: the body
at the perceived centre is carried to the target, then the scene is looked at again.

The selection: blocks whose mask reaches `sure` in state order (as the symbolic filter orders
the scene), then the unsure ones (mask between `min_mask` and `sure`) by decreasing mask (the
masked gumbel-softmax selection at temperature zero); a block no pixel of which is seen reads
nothing and is never selected.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any, Sequence

from spg.core.types import Direction, Vec3, step_head
from spg.lang.builder import ObjectInfo, PlaceOutcome
from spg.perception.acting import Disturb, PerceivedWorld
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_net import Grounder, filter_mask
from spg.world.config import CameraConfig
from spg.world.tabletop import TabletopEnv

if TYPE_CHECKING:
    from spg.core.movers import HeadMover


@dataclass(frozen=True)
class SightCall:
    """One evaluated filter: its words, the mask of every candidate block, the ids selected."""

    color: str
    shape: str
    masks: tuple[tuple[int, float], ...]
    selected: tuple[int, ...]

    def to_json(self) -> dict[str, Any]:
        """For RESULT.json `perceived_filters`."""
        return {
            "filter": [self.color, self.shape],
            "mask": {str(i): round(m, 4) for i, m in self.masks},
            "selected": list(self.selected),
        }


class SightBuilder:
    """The interpreter's Builder over a PerceivedWorld (see the module docstring)."""

    def __init__(self, world: PerceivedWorld, start: Vec3, mover: HeadMover | None = None) -> None:
        self.world = world
        self._start = start
        self._mover = mover

    @property
    def edge(self) -> float:
        """Block edge length (m)."""
        return self.world.env.config.edge

    def start_head(self) -> Vec3:
        """The head's initial position."""
        return self._start

    def objects(self) -> Sequence[ObjectInfo]:
        """The perceived blocks not yet placed, with their most probable words."""
        return [ObjectInfo(b.id, b.color, b.shape) for b in self.world.unplaced()]

    def move_head(self, head: Vec3, direction: Direction) -> Vec3:
        """One block edge in the given direction (or what a plugged-in mover says)."""
        if self._mover is not None:
            return self._mover.move(head, direction)
        return step_head(head, direction, self.edge)

    def object_position(self, obj_id: int) -> Vec3:
        """The block's perceived centre."""
        return self.world.block(obj_id).position

    def place(self, obj_id: int, at: Vec3) -> PlaceOutcome:
        """Carry what lies at the block's perceived centre to `at`; look again (PerceivedWorld.place)."""
        return self.world.place(obj_id, at)


class SightAgent:
    """Selector and builder of a program run on what the camera sees of `env` (after its reset)."""

    def __init__(
        self,
        env: TabletopEnv,
        grounder: Grounder,
        detector: DetectorConfig = DetectorConfig(),
        sure: float = 0.5,
        min_mask: float = 0.05,
        disturb: Disturb | None = None,
        cameras: tuple[CameraConfig, ...] = (),
    ) -> None:
        self.world = PerceivedWorld(env, grounder, detector, disturb, cameras=cameras)
        self.world.look()
        self.sure = sure
        self.min_mask = min_mask
        self.calls: list[SightCall] = []

    def builder(self, start: Vec3, mover: HeadMover | None = None) -> SightBuilder:
        """The Builder the interpreter places through."""
        return SightBuilder(self.world, start, mover)

    def __call__(self, objects: Sequence[ObjectInfo], color: Any, shape: Any) -> list[int]:
        """The perceived blocks the mask selects: sure ones in state order, then unsure ones by mask."""
        blocks = [self.world.block(o.id) for o in objects]
        masks = filter_mask([b.attributes for b in blocks], color, shape)
        masks = [m if b.votes > 0 else 0.0 for b, m in zip(blocks, masks)]
        sure = [b.id for b, m in zip(blocks, masks) if m >= self.sure]
        unsure = sorted(
            (-m, k, b.id) for k, (b, m) in enumerate(zip(blocks, masks)) if self.min_mask <= m < self.sure
        )
        selected = sure + [i for _m, _k, i in unsure]
        self.calls.append(
            SightCall(
                str(color), str(shape), tuple((b.id, m) for b, m in zip(blocks, masks)), tuple(selected)
            )
        )
        return selected

    def result_fields(self) -> dict[str, Any]:
        """What RESULT.json adds under `--perception` (SPEC §11): perceived, moves, and the rest."""
        w = self.world
        return {
            "perceived": [b.to_json() for b in w.initial],
            "moves": w.moves_json(),
            **w.extra_json(),
            "perceived_filters": [c.to_json() for c in self.calls],
        }
