"""A new colour word from images-only demonstrations: learned with everything else frozen."""

from __future__ import annotations

import math

import pytest
import torch

from spg.demos.generate import write_demo_set
from spg.demos.images_schema import load_images_demonstration
from spg.demos.schema import load_demonstration
from spg.perception.demos import perceive_frames
from spg.perception.new_word import NewWordConfig, NewWordError, learn_color_word


def test_chocolate_learned_and_nothing_else_moves(tiny_grounder, tmp_path):
    model, _ = tiny_grounder
    imgs = write_demo_set(
        "tower",
        None,
        None,
        [2, 3],
        1,
        11,
        tmp_path / "i",
        observations="images",
        color="chocolate",
        shape="dice",
    )
    truth = write_demo_set(
        "tower", None, None, [2, 3], 1, 11, tmp_path / "t", color="chocolate", shape="dice"
    )
    demos = [(load_images_demonstration(p), p.parent) for p in imgs]
    # judged on the first keyframe of the size-3 demonstration, against the simulator's colours
    frame = perceive_frames(demos[1][0], demos[1][1], model)[0]
    scene = load_demonstration(truth[1]).initial
    colors = [
        min(scene.objects, key=lambda o: math.dist(o.pose.position, d.position)).color
        for d in frame.detections
    ]
    probe = torch.from_numpy(frame.crops[[i for i, c in enumerate(colors) if c == "chocolate"]])
    result = learn_color_word(
        "chocolate", demos, model, NewWordConfig(iterations=60), {"chocolate: on chocolate blocks": probe}
    )
    new = result.grounder
    assert new.config.colors == model.config.colors + ("chocolate",)
    curve = result.curves["chocolate: on chocolate blocks"]
    assert len(curve) == 60 and curve[-1] > curve[0]  # P(chocolate) on chocolate blocks rose
    with torch.no_grad():
        old_logits, _ = model(torch.from_numpy(frame.crops))
        new_logits, _ = new(torch.from_numpy(frame.crops))
    # every known word exactly as before: bitwise, because it is the same computation (the frozen
    # features, and each word's logit computed on its own: Grounder.logits_against), not a tolerance
    assert torch.equal(old_logits, new_logits[:, :-1])
    p = torch.sigmoid(new_logits[:, -1]).tolist()
    choc = [v for v, c in zip(p, colors) if c == "chocolate"]
    other = [v for v, c in zip(p, colors) if c != "chocolate"]
    assert len(choc) >= 3 and other
    assert sum(choc) / len(choc) > 0.5 > sum(other) / len(other)
    with pytest.raises(NewWordError, match="known already"):
        learn_color_word("red", demos, model)
