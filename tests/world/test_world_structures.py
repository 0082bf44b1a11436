"""Every paper concept, sizes 1-6, built in PyBullet: the intended structure stands.

The expected cells are derived here from the concepts' geometric descriptions (x = right,
y = back, z = up; column runs towards the camera), not from the programs under test.
"""

from __future__ import annotations

import numpy as np
import pytest

from spg.concepts import CURRICULUM, paper_concepts
from spg.demos.synthetic import footprint
from spg.ground.demonstration import TaskSpec
from spg.lang import Interpreter, parse_call
from spg.world.config import WorldConfig
from spg.world.scenes import choose_start, distractor_kinds, scatter_blocks
from spg.world.sim_builder import SimBuilder
from spg.world.tabletop import TabletopEnv

Cell = tuple[int, int, int]
CONCEPTS = paper_concepts()


def _line(n: int, dx: int, dy: int, dz: int = 0) -> list[Cell]:
    """n cells from the origin stepping (dx, dy, dz)."""
    return [(i * dx, i * dy, i * dz) for i in range(n)]


def _towers(heights_at: dict[int, int]) -> list[Cell]:
    """Towers standing at x positions with the given heights."""
    return [(x, 0, z) for x, h in heights_at.items() for z in range(h)]


def _boundary(n: int) -> list[Cell]:
    """The border of the (n+1)x(n+1) square x in [-1, n-1], y in [-n, 0], corners left open."""
    xs, ys = range(-1, n), range(-n, 1)
    border = {(x, y, 0) for x in xs for y in ys if x in (-1, n - 1) or y in (-n, 0)}
    corners = {(x, y, 0) for x in (-1, n - 1) for y in (-n, 0)}
    return sorted(border - corners)


def _x(n: int) -> list[Cell]:
    """A 2x2 centre (x in {-1, 0}, y in {0, 1}) with an arm of n cells leaving each corner diagonally."""
    out = []
    for cx in (-1, 0):
        for cy in (0, 1):
            sx, sy = (1 if cx == 0 else -1), (1 if cy == 1 else -1)
            out += [(cx + sx * i, cy + sy * i, 0) for i in range(n)]
    return out


def _pyramid(n: int) -> list[Cell]:
    """Centred rows of 2n-1, 2n-3, ..., 1 blocks, one above the other."""
    return [(x, 0, z) for z in range(n) for x in range(z, 2 * n - 1 - z)]


def expected_cells(concept: str, n: int) -> list[Cell]:
    """The cells (relative to the head start) that concept(n) should fill."""
    simple = {
        "row": (1, 0, 0),
        "column": (0, -1, 0),
        "tower": (0, 0, 1),
        "inverted_row": (-1, 0, 0),
        "inverted_column": (0, 1, 0),
        "diagonal_45": (1, -1, 0),
        "diagonal_135": (-1, -1, 0),
        "diagonal_225": (-1, 1, 0),
        "diagonal_315": (1, 1, 0),
    }
    if concept in simple:
        return _line(n, *simple[concept])
    if concept == "staircase":
        return _towers({x: x + 1 for x in range(n)})
    if concept == "inverted_staircase":
        return _towers({-x: x + 1 for x in range(n)})
    if concept == "arch_bridge":
        return _towers({**{x: x + 1 for x in range(n)}, **{-1 - x: x + 1 for x in range(n)}})
    if concept == "pyramid":
        return _pyramid(n)
    if concept == "boundary":
        return _boundary(n)
    if concept == "x":
        return _x(n)
    raise KeyError(concept)


def build(
    env: TabletopEnv, concept: str, n: int, seed: int
) -> tuple[list[Cell], dict[int, np.ndarray], tuple, list]:
    """Lay out a scene for concept(n), execute it physically; expected cells, settled positions, start, trace."""
    cfg, e = env.config, env.config.edge
    rng = np.random.default_rng(seed)
    cells = expected_cells(concept, n)
    start = choose_start(rng, cfg, cells)
    keep_out = [(start[0] + c[0] * e, start[1] + c[1] * e, 0.0) for c in cells]
    kinds = [("blue", "lego")] * len(cells) + distractor_kinds(rng, 3, ("blue", "lego"))
    blocks = scatter_blocks(rng, cfg, [kinds[i] for i in rng.permutation(len(kinds))], keep_out)
    env.reset(seed, blocks)
    call = parse_call(TaskSpec(concept, (n,), "blue", "lego").call_text(), CONCEPTS)
    trace = Interpreter(CONCEPTS, SimBuilder(env, start)).run(call)
    return cells, {i: np.array(env.position(i)) for i in env.placed}, start, list(trace.placements)


def assert_structure(cells: list[Cell], positions: dict[int, np.ndarray], start: tuple, edge: float) -> None:
    """Each expected cell holds exactly one placed block (within 0.15 edge), and nothing else was placed."""
    assert len(positions) == len(cells), f"{len(positions)} blocks placed, expected {len(cells)}"
    if not cells:
        return
    targets = np.array([[start[i] + c[i] * edge for i in range(3)] for c in cells])
    pos = np.array(list(positions.values())).reshape(-1, 3)
    dist = np.linalg.norm(targets[:, None, :] - pos[None, :, :], axis=2)
    nearest = dist.argmin(axis=1)
    assert len(set(nearest.tolist())) == len(cells), "two expected cells share one block"
    worst = float(dist.min(axis=1).max())
    assert worst < 0.15 * edge, f"a block settled {worst:.4f} m from its cell"


@pytest.mark.parametrize("n", range(1, 7))
@pytest.mark.parametrize("concept", CURRICULUM)
def test_concept_builds_and_stands(env: TabletopEnv, concept: str, n: int) -> None:
    """concept(n) executed in PyBullet fills the expected cells and still stands after the physics runs on."""
    cells, _, start, placements = build(env, concept, n, seed=100 * n + CURRICULUM.index(concept))
    assert all(p.supported for p in placements), [p.reason for p in placements if not p.supported]
    drift = env.stability_check(0.5)
    assert drift < 0.05 * env.config.edge
    settled = {i: np.array(env.position(i)) for i in env.placed}
    assert_structure(cells, settled, start, env.config.edge)


@pytest.mark.parametrize("concept", ["tower", "pyramid"])
def test_size_ten_stands(env: TabletopEnv, concept: str) -> None:
    """A tower of 10 and a pyramid of 10 (100 blocks) stand under physics."""
    cells, _, start, placements = build(env, concept, 10, seed=7)
    assert all(p.supported for p in placements)
    assert env.stability_check(1.0) < 0.05 * env.config.edge
    assert_structure(cells, {i: np.array(env.position(i)) for i in env.placed}, start, env.config.edge)


def _program_cells(concept: str, n: int) -> list[Cell]:
    """The lattice cells the paper's program for concept(n) fills, in placement order."""
    return footprint(CONCEPTS, TaskSpec(concept, (n,), "any", "any"), WorldConfig().edge)


@pytest.mark.parametrize("concept", CURRICULUM)
def test_programs_fill_the_described_cells_on_the_lattice(concept: str) -> None:
    """The paper's program fills exactly the cells its description gives, sizes 1-10 (no physics)."""
    for n in range(1, 11):
        assert sorted(_program_cells(concept, n)) == sorted(expected_cells(concept, n)), (concept, n)


def test_worked_examples_hold_for_the_programs() -> None:
    """The descriptions' worked examples, checked on what the programs build."""
    assert _program_cells("boundary", 1) == []
    b4 = _program_cells("boundary", 4)
    assert len(b4) == 12 and (-1, 0, 0) not in b4 and (3, -4, 0) not in b4
    assert sorted(c[0] for c in _program_cells("pyramid", 3) if c[2] == 0) == [0, 1, 2, 3, 4]
    x3 = _program_cells("x", 3)
    assert len(x3) == 12 and {(0, 0, 0), (0, 1, 0), (-1, 0, 0), (-1, 1, 0)} <= set(x3)
    assert _program_cells("diagonal_45", 2) == [(0, 0, 0), (1, -1, 0)]


def test_world_config_used(env: TabletopEnv) -> None:
    """The environment uses the world configuration's edge."""
    assert env.config == WorldConfig()
