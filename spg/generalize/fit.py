"""Align same-shaped compressions of several demonstrations and fit their numbers in the sizes.

Every slot of every Lin (a loop-index coefficient or a constant) becomes an integer affine
function of the size argument(s): `Aff = (a, b_1, ..., b_K)` meaning a + b_1*n_1 + ... + b_K*n_K.
"""

from __future__ import annotations

import itertools
from typing import Sequence

from spg.generalize.forms import Form, lins, rebuild
from spg.generalize.tokens import Aff, GLin, Number

Sizes = tuple[int, ...]

MAX_COEF = 3


def _coef_vectors(k: int) -> tuple[tuple[int, ...], ...]:
    """Candidate size coefficients, simplest first (fewest non-zeros, smallest magnitudes)."""
    vecs = itertools.product(range(-MAX_COEF, MAX_COEF + 1), repeat=k)
    return tuple(
        sorted(vecs, key=lambda b: (sum(x != 0 for x in b), sum(abs(x) for x in b), [-x for x in b]))
    )


def fit_affine(values: Sequence[int], sizes: Sequence[Sizes]) -> Aff | None:
    """The simplest integer affine function of the sizes through all (sizes, value) points."""
    k = len(sizes[0])
    if len(set(sizes)) == 1:
        if len(set(values)) != 1:
            return None
        return single_guess(values[0], sizes[0])
    for b in _coef_vectors(k):
        a = values[0] - sum(x * s for x, s in zip(b, sizes[0]))
        if all(v == a + sum(x * s for x, s in zip(b, sz)) for v, sz in zip(values, sizes)):
            return (a,) + b
    return None


def single_guess(value: int, sizes: Sizes) -> Aff:
    """From one example: v = n + c, -n + c, 2n + c or -2n + c (|c| <= 1) when |v| >= 2, else a constant."""
    k = len(sizes)
    zero = (0,) * k
    if abs(value) >= 2:
        for mult in (1, -1, 2, -2):
            best = min(range(k), key=lambda i: abs(value - mult * sizes[i]))
            c = value - mult * sizes[best]
            if abs(c) <= 1 and abs(value) >= abs(mult) + 1:
                coefs = tuple(mult if i == best else 0 for i in range(k))
                return (c,) + coefs
    return (value,) + zero


def generalise(forms: Sequence[Form], sizes: Sequence[Sizes]) -> Form | None:
    """One form whose Lins are GLins (slot-wise Affs), or None when some number does not fit."""
    per_demo = [[lin.slots for lin in lins(f)] for f in forms]
    glins: list[Number] = []
    for f in range(len(per_demo[0])):
        at = [d[f] for d in per_demo]
        slots = []
        for slot in range(len(at[0])):
            vals = [lin[slot] for lin in at]
            if slot == 0:
                aff = fit_affine(vals, sizes)
            elif len(set(vals)) == 1:
                aff = (vals[0],) + (0,) * len(sizes[0])  # loop-index coefficients: constants first
            else:
                aff = fit_affine(vals, sizes)
            if aff is None:
                return None
            slots.append(aff)
        glins.append(tuple(slots))
    return rebuild(forms[0], glins)


def evaluate(glin: GLin, sizes: Sizes, env: Sequence[int]) -> int:
    """Value of a generalised Lin at the given sizes and loop-index values (outermost first)."""
    total = 0
    for slot, aff in enumerate(glin):
        v = aff[0] + sum(b * s for b, s in zip(aff[1:], sizes))
        total += v if slot == 0 else v * env[slot - 1]
    return total
