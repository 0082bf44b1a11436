"""`filter` evaluated by the grounding module on what the camera sees (the interpreter's selector hook).

At each `filter(color, shape)` the current scene is rendered, its blocks detected and grounded,
and every detected block gets the probability mask P(color) * P(shape). The robot acts on what
it perceived: a detection is linked to the block lying where it was detected (within half an
edge). The selected set holds the blocks whose mask reaches `sure` in scene order (as the
symbolic filter orders them), then the unsure ones (mask between `min_mask` and `sure`) in
decreasing order of their mask: the masked gumbel-softmax selection at temperature zero, so a
block the network is unsure of (a lego brick read as 40 % cube) is used only when the sure ones
run out; blocks below `min_mask` are masked out, and so is a detection that shows no pixel of
its own (a block inferred under another: its probabilities are flat, it reads nothing).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Sequence

from spg.lang.builder import ObjectInfo
from spg.perception.demos import perceive_frame
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_net import Attributes, Grounder, filter_mask
from spg.world.tabletop import TabletopEnv


@dataclass(frozen=True)
class PerceivedObject:
    """One detected block at one filter call: where, its box, its word probabilities, its mask value.

    `object_id` is the simulator block lying where it was detected (None: nothing there).
    """

    object_id: int | None
    position: tuple[float, float, float]
    box: tuple[float, float, float, float, float]
    attributes: Attributes
    mask: float

    def to_json(self, top: int = 3) -> dict[str, Any]:
        """JSON form: the `top` most probable colours and shapes with their probabilities."""
        a = self.attributes

        def best(d: dict[str, float]) -> dict[str, float]:
            return {k: round(v, 4) for k, v in sorted(d.items(), key=lambda kv: -kv[1])[:top]}

        return {
            "object_id": self.object_id,
            "position": [round(v, 5) for v in self.position],
            "box": [round(v, 5) for v in self.box],
            "color": a.color,
            "shape": a.shape,
            "colors": best(a.colors),
            "shapes": best(a.shapes),
            "mask": round(self.mask, 4),
        }


@dataclass(frozen=True)
class FilterCall:
    """One evaluated filter: its words, what was perceived, the ids selected."""

    color: str
    shape: str
    objects: tuple[PerceivedObject, ...]
    selected: tuple[int, ...]


class GroundedSelector:
    """A Selector (see spg.lang.interpreter) that grounds filter on rendered RGB-D of `env`.

    sure: from this mask on a block is selected in scene order; min_mask: blocks whose mask is
    below this are not selectable at all.
    """

    def __init__(
        self,
        env: TabletopEnv,
        grounder: Grounder,
        detector: DetectorConfig = DetectorConfig(),
        sure: float = 0.5,
        min_mask: float = 0.05,
    ) -> None:
        self.env = env
        self.grounder = grounder
        self.detector = detector
        self.sure = sure
        self.min_mask = min_mask
        self.calls: list[FilterCall] = []

    def __call__(self, objects: Sequence[ObjectInfo], color: Any, shape: Any) -> list[int]:
        """The available blocks that the mask selects: sure ones in scene order, then unsure ones by mask."""
        cfg = self.env.config
        rgb, depth, _ = self.env.render()
        frame = perceive_frame(rgb, depth, cfg.camera, cfg.edge, self.grounder, self.detector)
        words = self.grounder.config
        attrs = [
            Attributes(
                {c: float(frame.color_probs[i, j]) for j, c in enumerate(words.colors)},
                {s: float(frame.shape_probs[i, j]) for j, s in enumerate(words.shapes)},
            )
            for i in range(len(frame.detections))
        ]
        # a detection that shows no pixel of its own reads nothing: never selected, whatever the words
        mask = [m if d.votes > 0 else 0.0 for d, m in zip(frame.detections, filter_mask(attrs, color, shape))]
        where = {o.id: self.env.position(o.id) for o in objects}
        perceived = []
        best: dict[int, float] = {}
        for d, a, m in zip(frame.detections, attrs, mask):
            near = min(where, key=lambda i: math.dist(where[i], d.position), default=None)
            oid = near if near is not None and math.dist(where[near], d.position) < cfg.edge / 2 else None
            perceived.append(PerceivedObject(oid, d.position, d.box.as_tuple(), a, m))
            if oid is not None:
                best[oid] = max(best.get(oid, 0.0), m)
        sure = [o.id for o in objects if best.get(o.id, 0.0) >= self.sure]
        unsure = sorted(
            (-best[o.id], k, o.id)
            for k, o in enumerate(objects)
            if self.min_mask <= best.get(o.id, 0.0) < self.sure
        )
        selected = sure + [oid for _m, _k, oid in unsure]
        self.calls.append(FilterCall(str(color), str(shape), tuple(perceived), tuple(selected)))
        return selected

    def to_json(self) -> list[dict[str, Any]]:
        """Every filter call: words, perceived blocks (box, position, probabilities, mask), selection."""
        return [
            {
                "filter": [c.color, c.shape],
                "objects": [o.to_json() for o in c.objects],
                "selected": list(c.selected),
            }
            for c in self.calls
        ]
