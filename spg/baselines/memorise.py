"""The memorising calibration row: copy the nearest training demonstration's structure.

Not a competitor, a yardstick for the in-distribution numbers: the instruction is read with the
sketch parser (concept and size), the training demonstration of the same concept and the nearest
size is looked up, and its structure (the cells relative to the head's start, in placement order)
is given to the grounded blocks in scene order. In distribution every (concept, size) of the test
tasks has a training demonstration, so the row shows what "reproduce a seen structure" scores; on
Dataset III the nearest size is 5, so it shows what copying without generalising scores.
"""

from __future__ import annotations

from typing import Any, Sequence

import numpy as np

from spg.baselines.augment import task_of
from spg.baselines.features import Example
from spg.baselines.predict import Prediction, Query

Memory = list[dict[str, Any]]


def memory_of(examples: Sequence[Example]) -> Memory:
    """Each readable training example's concept, sizes and structure (cells in placement order)."""
    out: Memory = []
    for e in examples:
        task = task_of(e.instruction)
        if task is None or not e.moved.any():
            continue
        slots = e.slots()
        idx = np.flatnonzero(e.moved)
        cells = e.targets[idx[np.argsort(slots[idx])]]
        out.append({"concept": task.concept, "sizes": list(task.sizes), "cells": cells.round(4).tolist()})
    return out


def _nearest(memory: Memory, concept: str, sizes: Sequence[int]) -> np.ndarray | None:
    """The cells of the remembered structure of `concept` with the nearest sizes (None: not seen)."""
    same = [m for m in memory if m["concept"] == concept]
    if not same:
        return None

    def gap(m: dict[str, Any]) -> tuple[float, int]:
        s = list(m["sizes"])
        d = sum(abs(a - b) for a, b in zip(s, sizes)) + 10 * abs(len(s) - len(sizes))
        return (float(d), -int(sum(s)))

    return np.asarray(min(same, key=gap)["cells"], dtype=np.float64).reshape(-1, 3)


def predict_nearest(memory: Memory, queries: Sequence[Query]) -> list[Prediction]:
    """The nearest demonstration's structure on each query's grounded blocks (scene order)."""
    out = []
    for q in queries:
        e = q.example
        targets = e.positions.copy()
        task = task_of(e.instruction)
        cells = None if task is None else _nearest(memory, task.concept, task.sizes)
        grounded = q.grounded or frozenset()
        idx = [k for k, i in enumerate(e.ids) if i in grounded]
        if cells is None or not idx:
            out.append(Prediction((), targets, 1.0, 0, 0))
            continue
        n = min(len(idx), len(cells))
        for slot in range(n):
            targets[idx[slot]] = cells[slot]
        out.append(Prediction(tuple(e.ids[k] for k in idx[:n]), targets, 1.0, 1, 0))
    return out
