"""A scene's blocks as the camera sees them: detection matched to the blocks, attributes by argmax.

The agent of `spg do --perception` reasons (Z3 slot assignment, paper §5) over what perception
reports of the rendered initial scene instead of the simulator's attributes: the scene is laid
out in PyBullet and rendered once, its blocks detected and grounded (`perceive_frame`), and each
detection linked to the block lying where it was detected (within half an edge). A linked block
keeps its id and position and takes the grounding module's most probable colour and shape; a
block no detection is linked to is not seen, so the agent does not reason over it.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import Any, Callable, Sequence

from spg.core.types import BlockSpec
from spg.perception.demos import perceive_frame
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_net import Attributes, Grounder
from spg.perception.selector import PerceivedObject
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv


@dataclass(frozen=True)
class PerceivedScene:
    """The blocks with perceived attributes (seen ones only), every detection, the unseen block ids."""

    blocks: tuple[BlockSpec, ...]
    objects: tuple[PerceivedObject, ...]
    unseen: tuple[int, ...]

    def to_json(self) -> dict[str, Any]:
        """The `perceived` entry of RESULT.json: the detections of the initial scene, the unseen ids."""
        seen = [{k: v for k, v in o.to_json().items() if k != "mask"} for o in self.objects]
        return {"initial_scene": seen, "unseen": list(self.unseen)}


def perceive_blocks(
    blocks: Sequence[BlockSpec],
    world: WorldConfig,
    grounder: Grounder,
    detector: DetectorConfig = DetectorConfig(),
) -> PerceivedScene:
    """Render the scene of `blocks` in `world` (its camera), detect and ground it, link detections to blocks.

    A block seen by several detections takes the attributes of the one nearest to it. A detection
    that shows no pixel of its own (a block inferred under another) reads no colour or shape: it
    is listed among the objects but sees no block (a block it alone finds is unseen).
    """
    with TabletopEnv(world) as env:
        env.reset(seed=0, blocks=blocks)
        rgb, depth, _ = env.render()
        where = {b.id: env.position(b.id) for b in blocks}
    frame = perceive_frame(rgb, depth, world.camera, world.edge, grounder, detector)
    words = grounder.config
    objects: list[PerceivedObject] = []  # mask 1.0: no filter is evaluated here
    nearest: dict[int, tuple[float, Attributes]] = {}
    for i, d in enumerate(frame.detections):
        a = Attributes(
            {c: float(frame.color_probs[i, j]) for j, c in enumerate(words.colors)},
            {s: float(frame.shape_probs[i, j]) for j, s in enumerate(words.shapes)},
        )
        near = min(where, key=lambda k: math.dist(where[k], d.position), default=None)
        dist = math.dist(where[near], d.position) if near is not None else math.inf
        oid = near if near is not None and dist < world.edge / 2 else None
        objects.append(PerceivedObject(oid, d.position, d.box.as_tuple(), a, 1.0))
        if oid is not None and d.votes > 0 and (oid not in nearest or dist < nearest[oid][0]):
            nearest[oid] = (dist, a)
    seen = tuple(
        dataclasses.replace(b, color=nearest[b.id][1].color, shape=nearest[b.id][1].shape)
        for b in blocks
        if b.id in nearest
    )
    return PerceivedScene(seen, tuple(objects), tuple(b.id for b in blocks if b.id not in nearest))


def scene_perceiver(
    grounder: Grounder, detector: DetectorConfig = DetectorConfig()
) -> Callable[[Sequence[BlockSpec], WorldConfig], PerceivedScene]:
    """`perceive_blocks` with this grounding network: the `perceive` hook of `spg do --perception`."""
    return lambda blocks, world: perceive_blocks(blocks, world, grounder, detector)
