"""Identity across keyframes: which detection is the block that moved, and where a block stays."""

from __future__ import annotations

import numpy as np

from spg.core.types import Box
from spg.perception.demos import SeenFrame, track_objects
from spg.perception.detect import Detection

E = 0.05


def _det(x: float, y: float, votes: int) -> Detection:
    return Detection((x, y, E / 2), 0.0, Box(0.0, 0.0, 0.1, 0.1, 1.0), votes, np.arange(votes))


def _frame(*dets: Detection) -> SeenFrame:
    n = len(dets)
    return SeenFrame(
        tuple(dets), np.zeros((n, 5, 16, 16), np.float32), np.full((n, 2), 0.5), np.full((n, 1), 0.5)
    )


def test_the_moved_block_is_the_well_seen_newcomer_not_a_sliver_beside_it():
    first = _frame(_det(0.0, 0.0, 30), _det(0.3, 0.0, 30))
    # block 1 left its place; two new detections: a 5-pixel stray cell and the block itself
    second = _frame(_det(0.0, 0.0, 30), _det(0.5, 0.5, 5), _det(0.55, 0.5, 30))
    tracks, assigned = track_objects([first, second], E)
    moved = tracks[assigned[0][1]]
    assert moved.history[1][0] == (0.55, 0.5, E / 2)  # the 30-pixel detection took its identity
    stray = tracks[assigned[1][1]]
    assert stray.id != moved.id and stray.history[0][0] == (0.5, 0.5, E / 2)


def test_a_block_that_stays_keeps_its_position_until_it_is_seen_much_better():
    first = _frame(_det(0.0, 0.0, 40))
    second = _frame(_det(0.014, 0.0, 4))  # a placement hides most of it: a sliver, placed less exactly
    # a block put beside it: one surface, one lattice, a few more pixels, a worse centre
    third = _frame(_det(0.009, 0.0, 45))
    fourth = _frame(_det(0.001, 0.0, 90))  # a block in front of it taken away: seen twice as well
    tracks, _ = track_objects([first, second, third, fourth], E)
    (block,) = tracks
    assert [h[0][0] for h in block.history] == [0.0, 0.0, 0.0, 0.001]


def _seen(dets: list[Detection], shapes: list[list[float]]) -> SeenFrame:
    n = len(dets)
    return SeenFrame(
        tuple(dets), np.zeros((n, 5, 16, 16), np.float32), np.full((n, 2), 0.5), np.asarray(shapes)
    )


def test_a_covered_blocks_shape_is_read_where_nothing_rested_on_it():
    # shapes (cube, dice, lego): a die seen loose once, then five keyframes with a block on it,
    # where its pips are hidden and the network reads lego
    base, top = (
        _det(0.0, 0.0, 40),
        Detection((0.0, 0.0, 1.5 * E), 0.0, Box(0, 0, 0.1, 0.1, 1.0), 30, np.arange(30)),
    )
    frames = [_seen([base], [[0.05, 0.9, 0.05]])]
    frames += [_seen([base, top], [[0.05, 0.05, 0.9], [0.9, 0.05, 0.05]]) for _ in range(5)]
    tracks, assigned = track_objects(frames, E)
    die = tracks[assigned[0][0]]
    assert die.open_frames == 1 and int(np.argmax(die.shape_scores)) == 1  # dice
    assert int(np.argmax(die.covered_shape_log)) == 2  # what the covered keyframes alone say
    only_covered = track_objects(frames[1:], E)[0][0]  # never seen loose: the covered keyframes count
    assert only_covered.open_frames == 0 and int(np.argmax(only_covered.shape_scores)) == 2
