"""The grounded selector's decisions on a made-up perceived frame (no rendering, no network).

The frame (detections, their votes, their word probabilities) is what `perceive_frame` would
return; the selector must take the sure blocks first in scene order, then the unsure ones by
decreasing mask, drop those under `min_mask` and the detections with no pixel of their own,
use the product P(colour) * P(shape) as the mask, and link a detection to a block only within
half an edge.
"""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from spg.core.types import Box
from spg.lang.builder import ObjectInfo
from spg.perception import selector as selector_module
from spg.perception.grounding_net import Attributes, filter_mask
from spg.perception.selector import GroundedSelector

EDGE = 0.05
COLORS = ("red", "green")
SHAPES = ("cube", "lego")


class FakeEnv:
    """What the selector asks of the simulator: config, a render, where each block is."""

    def __init__(self, where: dict[int, tuple[float, float, float]]) -> None:
        self.config = SimpleNamespace(edge=EDGE, camera=None)
        self.where = where

    def render(self):
        return None, None, None

    def position(self, oid: int) -> tuple[float, float, float]:
        return self.where[oid]


def frame(dets: list[tuple[tuple[float, float, float], int, tuple[float, float], tuple[float, float]]]):
    """Detections (position, votes, P(red), P(green)) and (P(cube), P(lego))."""
    return SimpleNamespace(
        detections=[SimpleNamespace(position=p, votes=v, box=Box(0, 0, 0, 0, 0)) for p, v, _c, _s in dets],
        color_probs=np.array([c for _p, _v, c, _s in dets], float),
        shape_probs=np.array([s for _p, _v, _c, s in dets], float),
    )


def select(monkeypatch, where, dets, color="red", shape="any", **kw):
    monkeypatch.setattr(selector_module, "perceive_frame", lambda *a, **k: frame(dets))
    words = SimpleNamespace(config=SimpleNamespace(colors=COLORS, shapes=SHAPES))
    sel = GroundedSelector(FakeEnv(where), words, **kw)  # type: ignore[arg-type]
    objects = [ObjectInfo(i, "?", "?") for i in where]
    return sel(objects, color, shape), sel


def at(k: int) -> tuple[float, float, float]:
    return (k * 3 * EDGE, 0.0, EDGE / 2)


def test_sure_blocks_first_in_scene_order_then_unsure_by_mask(monkeypatch):
    where = {i: at(i) for i in range(6)}
    p = [0.6, 0.3, 0.9, 0.1, 0.02, 0.45]  # P(red) of blocks 0..5
    dets = [(at(i), 10, (p[i], 0.5), (1.0, 0.0)) for i in range(6)]
    chosen, sel = select(monkeypatch, where, dets)
    # sure (>= 0.5): 0, 2 in scene order (not by mask); unsure (0.05 .. 0.5) by decreasing mask:
    # 5, 1, 3; 4 masked out
    assert chosen == [0, 2, 5, 1, 3]
    (call,) = sel.calls
    assert call.selected == tuple(chosen) and [o.object_id for o in call.objects] == list(range(6))
    assert [o.mask for o in call.objects] == pytest.approx(p)


def test_thresholds_are_the_selector_s_own(monkeypatch):
    where = {i: at(i) for i in range(4)}
    dets = [(at(i), 10, (pr, 0.5), (1.0, 0.0)) for i, pr in enumerate([0.2, 0.5, 0.3, 0.05])]
    assert select(monkeypatch, where, dets)[0] == [1, 2, 0, 3]  # 0.5 is sure, 0.05 still selectable
    assert select(monkeypatch, where, dets, sure=0.1)[0] == [0, 1, 2, 3]  # three sure: scene order
    assert select(monkeypatch, where, dets, sure=0.6, min_mask=0.25)[0] == [1, 2]


def test_equal_masks_keep_scene_order(monkeypatch):
    where = {i: at(i) for i in range(3)}
    dets = [(at(i), 10, (0.3, 0.5), (1.0, 0.0)) for i in (2, 0, 1)]
    assert select(monkeypatch, where, dets)[0] == [0, 1, 2]


def test_the_mask_is_the_product_of_colour_and_shape(monkeypatch):
    where = {0: at(0), 1: at(1)}
    # block 0: P(red) 0.8, P(lego) 0.7 -> 0.56 (sure); a minimum would say 0.7. block 1: 0.9 * 0.5 = 0.45
    dets = [(at(0), 10, (0.8, 0.1), (0.3, 0.7)), (at(1), 10, (0.9, 0.1), (0.5, 0.5))]
    chosen, sel = select(monkeypatch, where, dets, shape="lego", sure=0.5)
    assert [o.mask for o in sel.calls[0].objects] == pytest.approx([0.56, 0.45])
    assert chosen == [0, 1]
    chosen, _ = select(monkeypatch, where, dets, shape="lego", sure=0.6)
    assert chosen == [0, 1]  # both unsure now: by mask, 0.56 before 0.45 (a minimum: 0.7, 0.5)
    a = Attributes({"red": 0.8}, {"lego": 0.7})
    assert filter_mask([a], "red", "lego") == pytest.approx([0.56])
    assert filter_mask([a], "any", "lego") == pytest.approx([0.7])
    assert filter_mask([a], "red", "die") == [0.0] and filter_mask([a], "blue", "any") == [0.0]


def test_a_detection_without_pixels_of_its_own_is_never_selected(monkeypatch):
    where = {0: at(0), 1: at(1)}
    dets = [(at(0), 0, (0.99, 0.0), (1.0, 0.0)), (at(1), 1, (0.99, 0.0), (1.0, 0.0))]
    chosen, sel = select(monkeypatch, where, dets)
    assert chosen == [1]  # one pixel of its own is enough
    assert [o.mask for o in sel.calls[0].objects] == [0.0, pytest.approx(0.99)]


def test_a_detection_links_to_a_block_within_half_an_edge(monkeypatch):
    where = {0: at(0), 1: at(1)}
    off = (at(1)[0] + 0.6 * EDGE, 0.0, EDGE / 2)  # nearest to block 1 but too far from it
    near = (at(0)[0] + 0.4 * EDGE, 0.0, EDGE / 2)
    dets = [(near, 10, (0.9, 0.0), (1.0, 0.0)), (off, 10, (0.9, 0.0), (1.0, 0.0))]
    chosen, sel = select(monkeypatch, where, dets)
    assert chosen == [0]
    assert [o.object_id for o in sel.calls[0].objects] == [0, None]


def test_two_detections_of_one_block_count_its_best(monkeypatch):
    where = {0: at(0), 1: at(1)}
    dets = [
        (at(0), 10, (0.2, 0.0), (1.0, 0.0)),
        (at(0), 10, (0.7, 0.0), (1.0, 0.0)),
        (at(1), 10, (0.6, 0.0), (1.0, 0.0)),
    ]
    assert select(monkeypatch, where, dets)[0] == [0, 1]  # block 0 is sure by its better detection
    dets[0], dets[1] = dets[1], dets[0]
    assert select(monkeypatch, where, dets)[0] == [0, 1]  # whichever detection comes first
    dets[0] = (at(0), 10, (0.1, 0.0), (1.0, 0.0))  # both of block 0's detections unsure now
    assert select(monkeypatch, where, dets)[0] == [1, 0]


def test_to_json_lists_each_call(monkeypatch):
    where = {0: at(0)}
    _chosen, sel = select(monkeypatch, where, [(at(0), 10, (0.81234567, 0.1), (0.9, 0.05))], shape="cube")
    (call,) = sel.to_json()
    assert call["filter"] == ["red", "cube"] and call["selected"] == [0]
    (obj,) = call["objects"]
    assert obj["object_id"] == 0 and obj["color"] == "red" and obj["shape"] == "cube"
    assert obj["colors"] == {"red": 0.8123, "green": 0.1} and obj["shapes"] == {"cube": 0.9, "lego": 0.05}
    assert obj["mask"] == round(0.81234567 * 0.9, 4)
    assert obj["position"] == [0.0, 0.0, 0.025] and obj["box"] == [0, 0, 0, 0, 0]
    assert list(sel.calls[0].objects[0].to_json(top=1)["colors"]) == ["red"]


def test_perceived_object_json_keeps_the_best_words_rounded():
    from spg.perception.selector import PerceivedObject

    colors = {"red": 0.1, "green": 0.7, "blue": 0.2, "white": 0.05, "black": 0.9}
    obj = PerceivedObject(
        4,
        (0.1234567, -0.2, 0.025),
        (0.1, 0.2, 0.3, 0.4, 1.2345678),
        Attributes(colors, {"cube": 0.5}),
        0.123456,
    )
    data = obj.to_json()
    assert data["colors"] == {"black": 0.9, "green": 0.7, "blue": 0.2}  # the three most probable
    assert data["position"] == [0.12346, -0.2, 0.025] and data["box"] == [0.1, 0.2, 0.3, 0.4, 1.23457]
    assert data["mask"] == 0.1235 and data["color"] == "black" and data["shape"] == "cube"


def test_no_block_to_link_a_detection_to(monkeypatch):
    chosen, sel = select(monkeypatch, {}, [(at(0), 10, (0.9, 0.0), (1.0, 0.0))])
    assert chosen == [] and [o.object_id for o in sel.calls[0].objects] == [None]
