"""Scores of a final state against the gold state: per-object 2-D IoU and box MSE, mean ± s.e."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Iterable, Sequence

from spg.core.types import Scene, box_iou


@dataclass(frozen=True)
class StateScore:
    """IoU and MSE (box + depth, in units of 1e-3) over the objects either run moved."""

    iou: float
    mse_e3: float
    n_objects: int


def moved_ids(initial: Scene, final: Scene, tol: float) -> set[int]:
    """Objects whose position changed by more than `tol` metres."""
    start = {o.id: o.pose.position for o in initial.objects}
    return {o.id for o in final.objects if math.dist(start[o.id], o.pose.position) > tol}


def score_state(initial: Scene, final: Scene, gold: Scene, edge: float) -> StateScore:
    """Compare the final state with the gold state object by object (same scene, same ids)."""
    ids = sorted(moved_ids(initial, final, edge / 4) | moved_ids(initial, gold, edge / 4))
    if not ids:
        return StateScore(1.0, 0.0, 0)
    ious, sq = [], []
    for i in ids:
        a, b = final.by_id(i).box.as_tuple(), gold.by_id(i).box.as_tuple()
        ious.append(box_iou(a, b))
        sq.append(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))
    return StateScore(sum(ious) / len(ids), 1e3 * sum(sq) / len(ids), len(ids))


def score_state_interchangeable(initial: Scene, final: Scene, gold: Scene, edge: float) -> StateScore:
    """`score_state` when blocks of one kind are interchangeable (an agent acting on what it perceives
    chooses its own red cube among several): the moved blocks of each true (colour, shape) are
    paired with the gold run's moved blocks of that kind by the assignment of highest total IoU
    (scipy's linear_sum_assignment); a moved block left unpaired is scored against its own place
    in the gold scene, as `score_state` does. With the same blocks chosen it equals `score_state`."""
    import numpy as np
    from scipy.optimize import linear_sum_assignment

    moved_f, moved_g = moved_ids(initial, final, edge / 4), moved_ids(initial, gold, edge / 4)
    if not moved_f | moved_g:
        return StateScore(1.0, 0.0, 0)

    def kind(i: int) -> tuple[str, str]:
        o = final.by_id(i)
        return (o.color, o.shape)

    ious, sq = [], []

    def add(a: tuple[float, ...], b: tuple[float, ...]) -> None:
        ious.append(box_iou(a, b))
        sq.append(sum((x - y) ** 2 for x, y in zip(a, b)) / len(a))

    for k in sorted({kind(i) for i in moved_f | moved_g}):
        fs = sorted(i for i in moved_f if kind(i) == k)
        gs = sorted(i for i in moved_g if kind(i) == k)
        iou = np.array(
            [[box_iou(final.by_id(f).box.as_tuple(), gold.by_id(g).box.as_tuple()) for g in gs] for f in fs]
        )
        rows, cols = linear_sum_assignment(-iou) if len(fs) and len(gs) else ([], [])
        paired_f = {fs[r] for r in rows}
        paired_g = {gs[c] for c in cols}
        for r, c in zip(rows, cols):
            add(final.by_id(fs[r]).box.as_tuple(), gold.by_id(gs[c]).box.as_tuple())
        for i in sorted((set(fs) - paired_f) | (set(gs) - paired_g)):
            add(final.by_id(i).box.as_tuple(), gold.by_id(i).box.as_tuple())
    return StateScore(sum(ious) / len(ious), 1e3 * sum(sq) / len(sq), len(ious))


@dataclass(frozen=True)
class MeanSE:
    """Mean and standard error of a sample."""

    mean: float
    se: float
    n: int

    def __str__(self) -> str:
        """'mean ± se' with two decimals."""
        return f"{self.mean:.2f} ± {self.se:.2f}"


def mean_se(values: Iterable[float]) -> MeanSE:
    """Mean ± standard error (sample s.d. / sqrt(n))."""
    xs: Sequence[float] = list(values)
    n = len(xs)
    if n == 0:
        return MeanSE(float("nan"), float("nan"), 0)
    m = sum(xs) / n
    if n == 1:
        return MeanSE(m, 0.0, 1)
    var = sum((x - m) ** 2 for x in xs) / (n - 1)
    return MeanSE(m, math.sqrt(var / n), n)


def relative_decrease(in_dist: float, ood: float) -> float:
    """Relative decrease in percent from in-distribution to out-of-distribution."""
    return 100.0 * (in_dist - ood) / in_dist if in_dist else float("nan")
