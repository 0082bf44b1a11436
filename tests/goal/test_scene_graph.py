"""The scene graph from camera boxes: adjacency found, on-top told from behind, turned blocks not related."""

import numpy as np

from spg.core.types import Direction
from spg.goal.scene_graph import related_closure, scene_graph
from spg.goal.types import Relation
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

E = WorldConfig().edge
CAM = Camera(WorldConfig().camera)


def graph(positions, yaws=None):
    pos = np.array(positions, float)
    return scene_graph(
        list(range(len(pos))), pos, np.zeros(len(pos)) if yaws is None else np.array(yaws), CAM, E
    )


def test_tower_row_and_behind():
    # 0 on the table, 1 on top of 0, 2 right of 0, 3 behind 0 (on the table), 4 far away
    rels = graph([(0, 0, E / 2), (0, 0, 1.5 * E), (E, 0, E / 2), (0, E, E / 2), (0.3, 0.2, E / 2)])
    assert rels == {
        Relation(Direction.TOP, 1, 0),
        Relation(Direction.RIGHT, 2, 0),
        Relation(Direction.BACK, 3, 0),
    }
    assert Relation(Direction.TOP, 3, 0) not in rels  # behind projects near on-top, depth tells them apart


def test_far_corner_of_the_table_and_turned_block():
    x, y = -0.7, 0.5
    rels = graph([(x, y, E / 2), (x + E, y, E / 2), (x, y, 1.5 * E)])
    assert rels == {Relation(Direction.RIGHT, 1, 0), Relation(Direction.TOP, 2, 0)}
    turned = graph([(0, 0, E / 2), (1.3 * E, 0, E / 2)], yaws=[0.0, np.pi / 4])
    assert turned == set()


def test_closure_follows_relations_either_way():
    rels = {Relation(Direction.TOP, 1, 0), Relation(Direction.RIGHT, 2, 1), Relation(Direction.TOP, 5, 4)}
    assert related_closure({0}, rels) == {0, 1, 2}
    assert related_closure({7}, rels) == {7}
