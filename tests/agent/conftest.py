"""Shared pieces of the agent tests: the paper's concepts and hand-made scenes."""

import pytest

from spg.concepts import paper_concepts
from spg.core.types import BlockSpec
from spg.world.config import WorldConfig

PAPER_EXAMPLES = (
    "Construct a staircase of size 5 such that all blocks have the same color as the block to their left. "
    "No block should have the same color as the block on top of it.",
    "Construct a tower of green die having the same height as the existing tower of white die.",
    "Construct a tower of total 6 blocks using alternating blue and red blocks.",
)


@pytest.fixture(scope="session")
def concepts():
    return paper_concepts()


def loose_blocks(kinds, first_id=0, world=WorldConfig(), y0=-0.5):
    """Blocks lying in a grid along the table's front edge (kinds: (colour, shape) pairs)."""
    e, out = world.edge, []
    for i, (c, s) in enumerate(kinds):
        x = -0.8 + (i % 20) * 3 * e
        y = y0 + (i // 20) * 3 * e
        out.append(BlockSpec(first_id + i, c, s, (x, y, e / 2)))
    return out


def stack(kind, n, x, y, first_id, world=WorldConfig(), step=(0, 0, 1)):
    """n blocks of one kind from (x, y) on the table, each one step further (a tower by default)."""
    e = world.edge
    return [
        BlockSpec(
            first_id + k,
            kind[0],
            kind[1],
            (x + step[0] * k * e, y + step[1] * k * e, e / 2 + step[2] * k * e),
        )
        for k in range(n)
    ]


from tests.cli.conftest import spg  # noqa: E402, F401  (the CLI)
