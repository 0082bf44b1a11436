"""The detector's lattice, decision by decision, on hand-made votes.

A connected surface's votes are cut into block-sized cells: `_offset` puts the cell walls where no
vote comes near (nearest the offset its extent suggests, `_extent_offset`), `_yaw` turns the
lattice with the side faces, `_refine` and `_own_centre` move it and a block's centre onto the
faces' exact votes. Renders (tests/perception/test_detect.py) exercise them only together, and a
detector this redundant finds most blocks even with one of them broken.

Lengths are in edges of E = 0.5 m: dyadic, so a vote can lie exactly on a tolerance.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from spg.perception.detect import (
    DetectorConfig,
    _extent_offset,
    _offset,
    _own_centre,
    _refine,
    _yaw,
)

E = 0.5
CFG = DetectorConfig()  # offset_steps 40 (a candidate every 1/40 edge), wall_margin 0.08 edge
STEP = 1 / 40


def votes(*edges: float) -> np.ndarray:
    return np.array(edges) * E


# a surface of three blocks whose walls lie at 0.25 + k edges; votes fill each cell but its walls
THREE = votes(*(0.25 + k + u / 10 for k in range(3) for u in range(1, 10)))


def test_the_walls_go_where_no_vote_comes_near():
    assert _offset(THREE, E, CFG, 0.6 * E) == pytest.approx(0.25 * E, abs=1e-12)
    assert _offset(THREE + 0.1 * E, E, CFG, 0.6 * E) == pytest.approx(0.35 * E, abs=1e-12)


def test_the_prior_is_kept_when_a_clear_candidate_is_within_one_step():
    assert _offset(THREE, E, CFG, 0.26 * E) == 0.26 * E  # 0.4 step from the clear 0.25: the prior itself
    assert _offset(THREE, E, CFG, 0.265 * E) == 0.265 * E  # 0.6 step
    assert _offset(THREE, E, CFG, 0.29 * E) == pytest.approx(0.25 * E, abs=1e-12)  # 1.6 steps: the candidate


def test_every_candidate_clear_the_nearest_to_the_prior_wins():
    few = votes(0.5, 0.5, 0.5)  # one vote position: every wall but near 0.5 is clear
    assert _offset(few, E, CFG, 0.2 * E) == 0.2 * E
    assert _offset(few, E, CFG, 0.48 * E) == pytest.approx(0.4 * E, abs=1e-12)  # 0.1 edge from the votes


def test_one_vote_near_a_wall_is_tolerated_two_are_not():
    one = votes(0.5, 0.5, 0.5, 0.5, 0.1)  # five votes: one near a wall at 0.1 is within tolerance
    assert _offset(one, E, CFG, 0.1 * E) == 0.1 * E
    two = votes(0.5, 0.5, 0.5, 0.1, 0.1)
    got = _offset(two, E, CFG, 0.1 * E)
    assert got != 0.1 * E and min(abs(got - 0.0), abs(got - 0.2 * E)) < 1e-12  # the nearest clear ones
    # with many votes a tenth of them may come near
    many = votes(*([0.5] * 30 + [0.1] * 3))
    assert _offset(many, E, CFG, 0.1 * E) == 0.1 * E
    many4 = votes(*([0.5] * 30 + [0.1] * 4))
    assert _offset(many4, E, CFG, 0.1 * E) != 0.1 * E


def test_a_vote_exactly_the_margin_from_a_wall_is_clear():
    cfg = DetectorConfig(wall_margin=0.125)  # 5 steps: votes at 0.5, walls at 0.375 or 0.625
    lone = votes(0.5, 0.5, 0.5)
    assert _offset(lone, E, cfg, 0.375 * E) == 0.375 * E
    assert _offset(lone, E, cfg, 0.625 * E) == 0.625 * E
    assert _offset(lone, E, cfg, 0.42 * E) == pytest.approx(0.375 * E, abs=1e-12)  # 0.42 is too near


def test_offsets_wrap_around_the_cell():
    # clear walls: 0.975 (0.035 from the prior 0.01, across the cell's end) and from 0.15 on
    wrap = votes(0.06, 0.06, 0.06, 0.5, 0.5, 0.5)
    assert _offset(wrap, E, CFG, 0.01 * E) == pytest.approx(0.975 * E, abs=1e-12)
    assert _offset(wrap, E, CFG, 0.12 * E) == pytest.approx(0.15 * E, abs=1e-12)


def test_extent_offset_makes_whole_cells():
    assert _extent_offset(votes(0.1, 3.1), E) == pytest.approx(0.1 * E, abs=1e-12)
    assert _extent_offset(votes(0.1, 2.95), E) == pytest.approx(0.025 * E, abs=1e-12)  # 2.85 edges: 3 cells
    assert _extent_offset(votes(0.2, 0.5), E) == pytest.approx(0.85 * E, abs=1e-12)  # less than one: one
    assert _extent_offset(votes(-0.4, 0.3, 1.6), E) == pytest.approx(0.6 * E, abs=1e-12)
    assert 0 <= _extent_offset(votes(-7.3, -5.3), E) < E


def _normals(*angles: float) -> np.ndarray:
    return np.array([[math.cos(a), math.sin(a), 0.0] for a in angles])


def test_yaw_from_side_faces():
    assert _yaw(_normals(0.2, 0.2 + math.pi / 2, 0.2 + math.pi, 0.2 - math.pi / 2)) == pytest.approx(0.2)
    assert _yaw(_normals(-0.3, -0.3 + math.pi, -0.3 + math.pi / 2)) == pytest.approx(-0.3)  # three suffice
    assert _yaw(_normals(0.3, 0.3 + math.pi)) == 0.0  # two are too few
    assert (
        _yaw(_normals(0.1, 0.1 + math.pi / 8, 0.1 + math.pi / 4, 0.1 + 3 * math.pi / 8)) == 0.0
    )  # no agreement
    # mostly agreeing: the mean direction (|z| > 0.5)
    agree = _yaw(_normals(0.2, 0.2, 0.2, 0.2 + math.pi / 8))
    assert 0.2 < agree < 0.2 + math.pi / 32
    # three faces square to 0.2 and one diagonal: the agreement is exactly one half, enough
    assert _yaw(_normals(0.2, 0.2 + math.pi / 2, 0.2 + math.pi, 0.2 + math.pi / 4)) == pytest.approx(0.2)


def test_own_centre_is_the_median_of_two_or_more_exact_votes_near_the_cell_centre():
    cell = 1.5 * E
    vals = votes(1.4, 1.45, 1.6, 3.0, 1.51)
    exact = np.array([True, True, True, True, False])
    assert _own_centre(vals, exact, cell, E) == pytest.approx(1.45 * E)  # 3.0 is far, 1.51 not exact
    assert _own_centre(vals[:2], exact[:2], cell, E) == pytest.approx(1.425 * E)
    assert _own_centre(vals[:1], exact[:1], cell, E) == cell  # one is not enough
    assert _own_centre(vals, ~exact, cell, E) == cell
    near = votes(1.26, 1.74)  # within a quarter edge either side
    assert _own_centre(near, np.array([True, True]), cell, E) == pytest.approx(1.5 * E)
    far = votes(1.24, 1.76, 1.3)
    assert _own_centre(far, np.array([True, True, True]), cell, E) == cell
    edge_on = votes(1.25, 1.75, 1.6)  # exactly a quarter edge off is too far
    assert _own_centre(edge_on, np.array([True, True, True]), cell, E) == cell


def test_refine_is_the_median_miss_of_the_exact_votes():
    cells = np.array([0, 0, 1, 2])
    vals = votes(0.75, 0.85, 1.8, 0.0)  # centres 0.75, 1.75 with offset 0.25: misses 0, 0.1, 0.05
    exact = np.array([True, True, True, False])
    assert _refine(vals, cells, 0.25 * E, exact, E) == pytest.approx(0.05 * E)
    assert _refine(vals, cells, 0.25 * E, np.array([True, False, False, False]), E) == 0.0
    assert _refine(vals, cells, 0.25 * E, np.array([False, True, False, True]), E) == pytest.approx(
        np.median([0.1, -2.75]) * E
    )


def _row_of_two():
    """Votes of a row of two blocks along x (centres x0, x0 + E at y0), as a camera in front sees it:
    their tops, their front faces (facing -y: votes on the centre plane y0) and the second block's
    right face (facing +x: votes on its centre plane, over the front part of the face only). The
    points seen span 1.9 edges along x, so the extent's guess of the walls is 0.05 edge off."""
    x0, y0, h = 0.3 * E + 0.0037, 0.6 * E + 0.0011, E / 2
    # dense enough that a wall anywhere inside a block comes near more than a tenth of the votes
    grid = [float(u) * E for u in np.linspace(-0.4, 0.4, 16)]
    v, n, top, pts = [], [], [], []
    for xc in (x0, x0 + E):
        for du in grid:
            for dv in grid:
                v.append((xc + du, y0 + dv, h))
                n.append((0.0, 0.0, 0.0))
                top.append(True)
                pts.append((xc + du, y0 + dv))
        for du in (-0.25 * E, 0.0, 0.25 * E):
            for dz in (0.2 * E, 0.5 * E, 0.8 * E):
                v.append((xc + du, y0, dz))
                n.append((0.0, -1.0, 0.0))
                top.append(False)
                pts.append((xc + du, y0 - E / 2))
    for dv in (-0.2 * E, -0.15 * E, -0.1 * E):
        for dz in (0.1 * E, 0.3 * E, 0.5 * E, 0.7 * E, 0.9 * E):
            v.append((x0 + E, y0 + dv, dz))
            n.append((1.0, 0.0, 0.0))
            top.append(False)
            pts.append((x0 + 1.5 * E, y0 + dv))
    return (x0, y0), np.array(v), np.array(n), np.array(top), np.array(pts)


def test_a_surface_s_cells_are_its_blocks_centred_on_their_exact_votes():
    from spg.perception.detect import _blocks_of_surface

    (x0, y0), v, n, top, extent = _row_of_two()
    pixels = np.arange(len(v)) + 100
    out = _blocks_of_surface(v, n, top, pixels, extent, E, CFG)
    assert len(out) == 2
    (a, yaw_a, pix_a), (b, yaw_b, pix_b) = sorted(out, key=lambda o: o[0][0])
    assert yaw_a == yaw_b == pytest.approx(0.0, abs=1e-12)
    # the second block's x from its right face, the first's from the lattice that face corrected;
    # y from the front faces (the right face's votes spread over y and are not exact there)
    assert a == pytest.approx((x0, y0, E / 2), abs=1e-9)
    assert b == pytest.approx((x0 + E, y0, E / 2), abs=1e-9)
    assert sorted(np.concatenate([pix_a, pix_b]).tolist()) == pixels.tolist()
    assert len(pix_a) == 16 * 16 + 9 and len(pix_b) == 16 * 16 + 9 + 15


def test_a_cell_needs_min_votes():
    from spg.perception.detect import _blocks_of_surface

    (_x0, _y0), v, n, top, extent = _row_of_two()
    out = _blocks_of_surface(v, n, top, np.arange(len(v)), extent, E, DetectorConfig(min_votes=266))
    assert len(out) == 1  # the first block has 265 votes
    assert (
        len(_blocks_of_surface(v, n, top, np.arange(len(v)), extent, E, DetectorConfig(min_votes=265))) == 2
    )


def test_weak_detections_the_camera_sees_through_are_dropped():
    from spg.perception.detect import _drop_empty
    from spg.world.config import WorldConfig
    from spg.world.tabletop import TabletopEnv

    world = WorldConfig()
    e = world.edge
    with TabletopEnv(world) as env:
        env.reset(0, [])
        _rgb, depth, _mask = env.render()  # the bare table: a block anywhere is seen through
    blocks = [((0.1 * k, 0.0, e / 2), 0.0, np.arange(n)) for k, n in enumerate((12, 11, 3, 40))]
    kept = _drop_empty(blocks, depth, world.camera, e, DetectorConfig())  # weak_votes 12
    assert [len(b[2]) for b in kept] == [12, 40]
    assert _drop_empty(blocks, depth, world.camera, e, DetectorConfig(weak_votes=4)) == [
        blocks[i] for i in (0, 1, 3)
    ]
    strict = DetectorConfig(support_seen_through=10_000)  # seen through at more points than probed: kept
    assert len(_drop_empty(blocks, depth, world.camera, e, strict)) == 4
