"""Every registered grounding network kind loads a folder's network (and `ensure` finds it there
without training), and the network grounds the blocks of a render: one colour and one shape
probability per word and detected block, the colours mostly right.

A kind registered in spg.perception.models.GROUNDERS is run here without a test of its own (the
folder holds the session's tiny CNN checkpoint: a kind reading other files needs its own here).
"""

from __future__ import annotations

import numpy as np
import pytest

from spg.core.types import BlockSpec
from spg.perception.demos import perceive_frame
from spg.perception.detect import DetectorConfig
from spg.perception.grounding_train import save_grounder
from spg.perception.models import GROUNDERS
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv

CONFIG = WorldConfig()
E = CONFIG.edge
BLOCKS = [
    BlockSpec(0, "red", "dice", (0.05, 0.05, E / 2)),
    BlockSpec(1, "blue", "dice", (-0.1, 0.1, E / 2)),
    BlockSpec(2, "green", "dice", (-0.2, 0.2, E / 2)),
]


@pytest.mark.parametrize("name", GROUNDERS.names())
def test_every_grounder_loads_and_grounds(name, tiny_grounder, tmp_path):
    save_grounder(tiny_grounder[0], tmp_path, tiny_grounder[1])
    kind = GROUNDERS.get(name)
    said: list[str] = []
    model = kind.load(tmp_path)
    assert kind.ensure(tmp_path, said.append) is not None and said == []  # found, not trained
    with TabletopEnv(CONFIG) as env:
        env.reset(0, BLOCKS)
        rgb, depth, _mask = env.render()
    frame = perceive_frame(rgb, depth, CONFIG.camera, E, model, DetectorConfig())
    assert len(frame.detections) == 3
    assert frame.color_probs.shape == (3, len(model.config.colors))
    assert ((frame.color_probs >= 0) & (frame.color_probs <= 1)).all()
    colors = model.config.colors
    by_x = sorted(range(3), key=lambda i: -frame.detections[i].position[0])  # red, blue, green by x
    named = [colors[int(np.argmax(frame.color_probs[i]))] for i in by_x]
    assert sum(a == b.color for a, b in zip(named, BLOCKS)) >= 2
