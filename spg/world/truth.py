"""Where a perceiving path may touch the simulator's truth: a marker the no-oracle tests enforce.

Under `--perception` the agent decides from images only. It still lives in a simulated world:
the world is laid out (reset), a gripper moves what lies where it reaches (the executor's
physics query and the placement), and the final scene is recorded so that `checks` can be
judged on ground truth. Each of those is wrapped in `ground_truth(why)`. Nothing else on the
perceiving path may read a pose, an id or an attribute of the simulator: the tests replace
those queries by ones that raise outside `ground_truth` (tests/perception/test_no_oracle.py).

The marker has no effect on what the code computes.
"""

from __future__ import annotations

from contextlib import contextmanager
from contextvars import ContextVar
from typing import Iterator

_WHY: ContextVar[tuple[str, ...]] = ContextVar("spg_ground_truth", default=())


@contextmanager
def ground_truth(why: str) -> Iterator[None]:
    """Inside: the simulator's truth is read on purpose (`why`: world set-up, gripper, record)."""
    token = _WHY.set((*_WHY.get(), why))
    try:
        yield
    finally:
        _WHY.reset(token)


def truth_reasons() -> tuple[str, ...]:
    """The open `ground_truth` blocks, innermost last (empty: a decision is being made)."""
    return _WHY.get()
