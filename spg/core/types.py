"""The shared vocabulary: small frozen dataclasses every module speaks."""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import Enum

Vec3 = tuple[float, float, float]
Quat = tuple[float, float, float, float]
IDENTITY_QUAT: Quat = (0.0, 0.0, 0.0, 1.0)


class Direction(str, Enum):
    """A world-aligned head direction (docs/design.md, "The world"): right=+x, back=+y, top=+z."""

    RIGHT = "right"
    LEFT = "left"
    BACK = "back"
    FRONT = "front"
    TOP = "top"

    @property
    def unit(self) -> tuple[int, int, int]:
        """The integer lattice step of this direction."""
        return _UNITS[self]

    @classmethod
    def parse(cls, text: str) -> Direction:
        """Read a direction name, accepting the paper's synonyms."""
        key = text.strip().lower()
        key = _SYNONYMS.get(key, key)
        try:
            return cls(key)
        except ValueError:
            names = ", ".join(d.value for d in cls)
            raise ValueError(f"unknown direction {text!r} (expected one of: {names})") from None


_UNITS = {
    Direction.RIGHT: (1, 0, 0),
    Direction.LEFT: (-1, 0, 0),
    Direction.BACK: (0, 1, 0),
    Direction.FRONT: (0, -1, 0),
    Direction.TOP: (0, 0, 1),
}
_SYNONYMS = {"up": "top", "above": "top", "behind": "back", "forward": "front"}


def step_head(head: Vec3, direction: Direction, edge: float) -> Vec3:
    """The analytic move_head: one block edge along the world-aligned direction."""
    u = direction.unit
    return (head[0] + u[0] * edge, head[1] + u[1] * edge, head[2] + u[2] * edge)


@dataclass(frozen=True)
class Box:
    """Image-plane bounding box normalised to [0, 1] plus the depth (m) of the centre."""

    x1: float
    y1: float
    x2: float
    y2: float
    d: float

    def as_tuple(self) -> tuple[float, float, float, float, float]:
        """The five numbers in the paper's order."""
        return (self.x1, self.y1, self.x2, self.y2, self.d)

    @property
    def area(self) -> float:
        """Area of the 2-D box."""
        return max(0.0, self.x2 - self.x1) * max(0.0, self.y2 - self.y1)

    def iou(self, other: Box) -> float:
        """2-D intersection over union with another box."""
        return box_iou(self.as_tuple(), other.as_tuple())


def box_iou(a: tuple[float, ...], b: tuple[float, ...]) -> float:
    """2-D IoU of two (x1, y1, x2, y2, ...) tuples."""
    ix = min(a[2], b[2]) - max(a[0], b[0])
    iy = min(a[3], b[3]) - max(a[1], b[1])
    if ix <= 0.0 or iy <= 0.0:
        return 0.0
    inter = ix * iy
    union = (a[2] - a[0]) * (a[3] - a[1]) + (b[2] - b[0]) * (b[3] - b[1]) - inter
    return inter / union if union > 0.0 else 0.0


@dataclass(frozen=True)
class Pose:
    """A world pose: position (m) and quaternion (x, y, z, w)."""

    position: Vec3
    orientation: Quat = IDENTITY_QUAT


@dataclass(frozen=True)
class ObjectState:
    """One block as the learner sees it: id, attributes, box; the world pose rides along."""

    id: int
    color: str
    shape: str
    box: Box
    pose: Pose


@dataclass(frozen=True)
class Scene:
    """A settled tabletop state: every object's state."""

    objects: tuple[ObjectState, ...]

    def by_id(self, obj_id: int) -> ObjectState:
        """The object with this id."""
        for obj in self.objects:
            if obj.id == obj_id:
                return obj
        raise KeyError(obj_id)

    @property
    def ids(self) -> tuple[int, ...]:
        """Object ids in scene order."""
        return tuple(o.id for o in self.objects)


@dataclass(frozen=True)
class BlockSpec:
    """What a scene asks for: one block's attributes and where it starts."""

    id: int
    color: str
    shape: str
    position: Vec3
    yaw: float = 0.0


# ----- grounded actions (the plan vocabulary of MCTS and the executed trace) -----


@dataclass(frozen=True)
class MoveHead:
    """move_head(direction)."""

    direction: Direction

    def __str__(self) -> str:
        return f"move_head('{self.direction.value}')"


@dataclass(frozen=True)
class KeepAtHead:
    """keep_at_head(objects): place the first object of the set at the head."""

    def __str__(self) -> str:
        return "keep_at_head(objects)"


@dataclass(frozen=True)
class StoreHead:
    """store_head(): push the head position."""

    def __str__(self) -> str:
        return "store_head()"


@dataclass(frozen=True)
class ResetHead:
    """reset_head(): pop the head position."""

    def __str__(self) -> str:
        return "reset_head()"


@dataclass(frozen=True)
class MakeConcept:
    """Make_<concept>(size): a macro-action that runs a library concept."""

    concept: str
    size: int

    def __str__(self) -> str:
        return f"{self.concept}({self.size}, objects)"


Action = MoveHead | KeepAtHead | StoreHead | ResetHead | MakeConcept
PRIMITIVE_MOVES: tuple[MoveHead, ...] = tuple(MoveHead(d) for d in Direction)


@dataclass(frozen=True)
class Plan:
    """A grounded action sequence and the reward it earned against a demonstration."""

    actions: tuple[Action, ...]
    reward: float
    placements_matched: int = 0
    placements_expected: int = 0

    def __str__(self) -> str:
        return "; ".join(str(a) for a in self.actions)


@dataclass(frozen=True)
class PlacementRecord:
    """One executed keep_at_head: which object, the target, and where it came to rest."""

    object_id: int
    target: Vec3
    final: Vec3
    supported: bool
    reason: str = ""


@dataclass(frozen=True)
class ExecutionTrace:
    """What executing a program did: primitive steps and the placements they made."""

    steps: tuple[str, ...] = field(default_factory=tuple)
    placements: tuple[PlacementRecord, ...] = field(default_factory=tuple)


def box_similarity(a: Box, b: Box, edge: float) -> float:
    """Depth-aware IoU: 2-D IoU scaled down by the depth gap (one edge apart -> 0).

    The camera looks down at the table, so the cell on top of a block and the cell behind it
    project to nearly the same 2-D box; their depths differ by more than an edge.
    """
    return box_iou(a.as_tuple(), b.as_tuple()) * max(0.0, 1.0 - abs(a.d - b.d) / edge)
