"""Pruning of the primitive actions A_p: a policy proposes the one primitive to keep per state.

`OraclePolicyStandIn` is a STAND-IN for the learned reactive policy pi_neural (paper §4.2,
trained on the twin-tower corpus by the neural helper). It reads the same inputs — the current
head box and the next expected box — and answers analytically. Anything implementing
`spg.core.movers.PrimitivePolicy` (e.g. the neural policy) plugs in instead.
"""

from __future__ import annotations

import math

from spg.core.movers import PolicyAction
from spg.core.types import Box, Direction, KeepAtHead, MoveHead, Vec3, box_similarity
from spg.world.geometry import Camera

_KEEP = KeepAtHead()
_MOVES = tuple(MoveHead(d) for d in Direction)


class OraclePolicyStandIn:
    """Stand-in for pi_neural: keep when the head box coincides with the next box, else the best move."""

    name = "oracle-stand-in"

    def __init__(self, camera: Camera, edge: float, threshold: float = 0.5) -> None:
        self.camera, self.edge, self.threshold = camera, edge, threshold
        self._points: dict[Box, Vec3] = {}

    def _point(self, box: Box) -> Vec3:
        """World point of a box (back-projected, cached per box)."""
        p = self._points.get(box)
        if p is None:
            p = self._points[box] = self.camera.backproject(box)
        return p

    def propose(self, head_box: Box, next_box: Box) -> PolicyAction:
        """keep_at_head if similarity >= threshold, else the move that shrinks the (lattice) gap most.

        The gap is measured in whole cells (so physics jitter does not break ties, and ties go
        to the first direction in `Direction` order); when no move shrinks it (the target lies
        below the head) the move that shrinks the metric gap most is returned anyway.
        """
        if box_similarity(head_box, next_box, self.edge) >= self.threshold:
            return _KEEP
        h, t = self._point(head_box), self._point(next_box)
        delta = [(t[i] - h[i]) / self.edge for i in range(3)]
        cells = [round(v) for v in delta]
        now = sum(v * v for v in cells)
        best, best_gap = None, now
        for m in _MOVES:
            u = m.direction.unit
            gap = sum((cells[i] - u[i]) ** 2 for i in range(3))
            if gap < best_gap:
                best, best_gap = m, gap
        if best is not None:
            return best
        return min(_MOVES, key=lambda m: math.dist(delta, m.direction.unit))
