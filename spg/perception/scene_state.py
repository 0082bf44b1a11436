"""The agent's state under `--perception`: the blocks its camera sees, and following them over time.

A `PerceivedBlock` is one detection as the agent keeps it: its own id (detection order of the
first observation; later newcomers take the next free ids), its centre and yaw from depth, its
colour and shape probabilities from the grounding network. Positions are rounded to 0.01 mm
once, here, so that the `from` of a move and the `perceived` entry of RESULT.json are the same
numbers.

`observe` renders the scene (RGB and depth only: the renderer's instance mask is simulator
truth and is thrown away), detects and grounds it. `track` follows the state into a new
observation: each block expected somewhere (where it was, or where the agent put it) takes the
nearest detection within half an edge of that place; a block that stayed keeps its position
(a neighbour placed beside it shifts the lattice its depth is read on, not the block); a
block the new image does not show stays where it was last seen, marked unseen; a detection no
block claims is a newcomer.

A block another rests on is *covered*: its top is hidden, and what tells a cube from a lego
brick (the studs) is on top, so no view of it can tell them apart (spg.perception.shape_evidence:
0 pixels differ) and the grounding network splits between the two. A covered block is taken to
be of a shape word the instruction names unless its pixels rule the word out (PLAUSIBLE), and
its shape is read again once it is uncovered: `track` prefers a reading with nothing on the
block to any covered one (as the demonstrations' tracking does, spg.perception.demos). So an
agent repairing a tower keeps a covered block it needs, sees its top when the arm has taken
off what stood on it, and plans again from that image if it was wrong.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any, Mapping, Sequence

import numpy as np

from spg.core.types import BlockSpec, ObjectState, Pose, Scene, Vec3
from spg.perception.demos import SeenFrame, perceive_frame
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_net import Attributes, Grounder
from spg.perception.support import is_covered
from spg.world.config import CameraConfig
from spg.world.geometry import Camera
from spg.world.tabletop import TabletopEnv

SURE = 0.5
"""A colour word the instruction names is a block's colour when its probability reaches this."""

PLAUSIBLE = 0.2
"""A covered block is of a named shape word whose probability reaches this (its pixels do not rule it out)."""

STAY = 0.15
"""A block matched within this many edges of where it was is taken not to have moved."""


@dataclass(frozen=True)
class PerceivedBlock:
    """One block as the agent knows it: id, centre (m), yaw (rad), word probabilities, pixels seen."""

    id: int
    position: Vec3
    yaw: float
    p_color: tuple[tuple[str, float], ...]
    p_shape: tuple[tuple[str, float], ...]
    votes: int
    seen: bool = True
    """Whether the last observation detected it (`votes`: the most pixels any observation showed)."""
    named: frozenset[str] = frozenset()
    """Colour and shape words the instruction names: one of them is the block's when sure (SURE)."""
    covered: bool = False
    """Whether its shape words were read with a block resting on it (its top hidden)."""

    @property
    def attributes(self) -> Attributes:
        """The word probabilities as the grounding module's Attributes."""
        return Attributes(dict(self.p_color), dict(self.p_shape))

    @property
    def color(self) -> str:
        """Its colour word: the surest of the instruction's words that reach SURE (as `filter` selects),
        else the most probable word (probabilities are independent per word: a word learned after
        the others can be sure on a block whose older neighbour word is surer still)."""
        sure = [(p, w) for w, p in self.p_color if w in self.named and p >= SURE]
        return max(sure)[1] if sure else self.attributes.color

    @property
    def shape(self) -> str:
        """Its shape word, by the same rule as `color`; a covered block's by PLAUSIBLE (a cube under a
        block shows no top: a lego brick's studs would be hidden there too, and the network is
        unsure between the two until the block is uncovered)."""
        bar = PLAUSIBLE if self.covered else SURE
        sure = [(p, w) for w, p in self.p_shape if w in self.named and p >= bar]
        return max(sure)[1] if sure else self.attributes.shape

    def spec(self) -> BlockSpec:
        """As a BlockSpec (the form the slot assignment and the goal planner reason over)."""
        return BlockSpec(self.id, self.color, self.shape, self.position, self.yaw)

    def to_json(self) -> dict[str, Any]:
        """The RESULT.json `perceived` entry (SPEC §11)."""
        return {
            "id": self.id,
            "position": list(self.position),
            "yaw": self.yaw,
            "color": self.color,
            "shape": self.shape,
            "p_color": {k: round(v, 4) for k, v in self.p_color},
            "p_shape": {k: round(v, 4) for k, v in self.p_shape},
        }


def _rounded(p: Sequence[float]) -> Vec3:
    x, y, z = (round(float(v), 5) for v in p)
    return (x, y, z)


def blocks_of_frame(
    frame: SeenFrame, grounder: Grounder, first_id: int = 0, named: frozenset[str] = frozenset()
) -> tuple[PerceivedBlock, ...]:
    """The detections of one grounded frame as PerceivedBlocks, ids from `first_id` in detection order."""
    words = grounder.config
    out = []
    for i, d in enumerate(frame.detections):
        pc = tuple((c, float(frame.color_probs[i, j])) for j, c in enumerate(words.colors))
        ps = tuple((s, float(frame.shape_probs[i, j])) for j, s in enumerate(words.shapes))
        out.append(
            PerceivedBlock(first_id + i, _rounded(d.position), round(d.yaw, 5), pc, ps, d.votes, True, named)
        )
    return tuple(out)


def observe(
    env: TabletopEnv,
    grounder: Grounder,
    detector: DetectorConfig = DetectorConfig(),
    cameras: Sequence[CameraConfig] = (),
    named: frozenset[str] = frozenset(),
) -> tuple[PerceivedBlock, ...]:
    """Render `env` (its camera, or each of `cameras`, fused: spg.perception.views), detect and ground:
    the detections, ids 0, 1, ...

    named: the colour words of the instruction (PerceivedBlock.color)."""
    from spg.perception.views import fuse

    per_view = []
    for cam in cameras or (env.config.camera,):
        own = getattr(env.placer, "own_bodies", None)  # a robot filters itself out of the image
        rgb, depth, _truth = env.render(camera=cam, hide=own() if own is not None else ())
        del _truth  # the instance mask is the simulator's: never read
        frame = perceive_frame(rgb, depth, cam, env.config.edge, grounder, detector)
        per_view.append(blocks_of_frame(frame, grounder, named=named))
    blocks = fuse(per_view, env.config.edge) if len(per_view) > 1 else list(per_view[0])
    return with_cover(tuple(replace(b, id=i) for i, b in enumerate(blocks)), env.config.edge)


def with_cover(blocks: Sequence[PerceivedBlock], edge: float) -> tuple[PerceivedBlock, ...]:
    """The blocks of one observation, each marked covered when another of them rests on it."""
    centres = [b.position for b in blocks]
    return tuple(
        replace(b, covered=is_covered(b.position, [c for k, c in enumerate(centres) if k != i], edge))
        for i, b in enumerate(blocks)
    )


def track(
    state: Sequence[PerceivedBlock],
    seen: Sequence[PerceivedBlock],
    edge: float,
    expected: Mapping[int, Vec3] | None = None,
) -> tuple[PerceivedBlock, ...]:
    """The state followed into a new observation `seen` (see the module docstring).

    expected: where blocks should now be (id: centre), for blocks the agent moved; every other
    block is expected where it was. Matching is greedy by distance, within half an edge.
    """
    expect = {b.id: (expected or {}).get(b.id, b.position) for b in state}
    pairs = sorted(
        (math.dist(expect[b.id], d.position), k, j)
        for k, b in enumerate(state)
        for j, d in enumerate(seen)
        if math.dist(expect[b.id], d.position) < edge / 2
    )
    taken_b: dict[int, int] = {}
    taken_d: set[int] = set()
    for _dist, k, j in pairs:
        if k not in taken_b and j not in taken_d:
            taken_b[k] = j
            taken_d.add(j)
    out = []
    for k, b in enumerate(state):
        if k not in taken_b:
            out.append(replace(b, seen=False))
            continue
        d = seen[taken_b[k]]
        stayed = math.dist(b.position, d.position) < STAY * edge
        pos, yaw = (b.position, b.yaw) if stayed else (d.position, d.yaw)
        color = b.p_color if b.votes >= d.votes else d.p_color
        # shape: a reading with nothing on the block beats a covered one, else the most pixels
        keep = (not b.covered, b.votes) >= (not d.covered, d.votes)
        shape, covered = (b.p_shape, b.covered) if keep else (d.p_shape, d.covered)
        votes = max(b.votes, d.votes)
        out.append(PerceivedBlock(b.id, pos, yaw, color, shape, votes, True, b.named, covered))
    next_id = max((b.id for b in state), default=-1) + 1
    for j, d in enumerate(seen):
        if j not in taken_d:
            out.append(replace(d, id=next_id))
            next_id += 1
    return tuple(out)


def as_scene(blocks: Sequence[PerceivedBlock], camera: CameraConfig, edge: float) -> Scene:
    """The perceived blocks as a Scene (argmax words, boxes projected from the perceived poses)."""
    cam = Camera(camera)
    objs = []
    for b in blocks:
        q = (0.0, 0.0, math.sin(b.yaw / 2.0), math.cos(b.yaw / 2.0))
        objs.append(
            ObjectState(b.id, b.color, b.shape, cam.box_of_block(b.position, edge, q), Pose(b.position, q))
        )
    return Scene(tuple(objs))


def likeness(a: PerceivedBlock, b: PerceivedBlock) -> float:
    """How alike two blocks look: the dot products of their colour and of their shape probabilities."""
    ca, cb = np.array([v for _k, v in a.p_color]), np.array([v for _k, v in b.p_color])
    sa, sb = np.array([v for _k, v in a.p_shape]), np.array([v for _k, v in b.p_shape])
    return float(np.dot(ca, cb) * np.dot(sa, sb))
