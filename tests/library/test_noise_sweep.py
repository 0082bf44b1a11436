"""The noise sweep measures program accuracy by learning and executing, and plots it."""

from __future__ import annotations

import numpy as np
from PIL import Image

from spg.concepts import paper_concepts
from spg.demos.snap import snap_to_lattice
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import TaskSpec
from spg.library.noise_sweep import NoisePoint, NoiseSweepConfig, jitter_within, plot_sweep, run_noise_sweep


def test_snapping_restores_the_exact_boxes_of_a_jittered_demo() -> None:
    truth = paper_concepts()
    demo = lattice_demo(truth, TaskSpec("staircase", (3,), "red", "cube"), np.random.default_rng(1))
    noisy = jitter_within(demo, 0.3, np.random.default_rng(2))
    assert noisy.keyframes[-1] != demo.keyframes[-1]
    assert snap_to_lattice(noisy).keyframes[-1].objects == demo.keyframes[-1].objects


def test_a_small_sweep_learns_at_zero_jitter_and_plots(tmp_path) -> None:
    cfg = NoiseSweepConfig(levels=(0.0,), concepts=("tower",), seeds=(0,), snap=(True,), expansions=500)
    (point,) = run_noise_sweep(cfg)
    assert point.accuracy == 1.0 and point.learned == point.tried == 1
    pts = [
        NoisePoint(j, s, 1.0 - j * (0 if s else 2), 1, 1, 0.1) for j in (0.0, 0.2, 0.4) for s in (True, False)
    ]
    png = plot_sweep(pts, tmp_path / "sweep.png")
    with Image.open(png) as im:
        assert im.size[0] > 300 and im.size[1] > 200


def test_snapping_reads_a_far_depth_error_as_the_supported_cell() -> None:
    import dataclasses

    from spg.core.types import Scene
    from spg.demos.snap import snap_box
    from spg.world.config import WorldConfig
    from spg.world.geometry import Camera

    truth = paper_concepts()
    demo = lattice_demo(truth, TaskSpec("tower", (3,), "red", "cube"), np.random.default_rng(3))
    last = demo.keyframes[-1]
    top = demo.keyframes[-1].objects.index(max(last.objects, key=lambda o: o.pose.position[2]))
    obj = last.objects[top]
    far = dataclasses.replace(obj.box, d=obj.box.d + 0.7 * demo.edge)  # beyond half an edge of depth
    assert (
        snap_box(far, Camera(WorldConfig().camera), demo.start_head, demo.edge) != obj.box
    )  # plain rounding
    objs = list(last.objects)
    objs[top] = dataclasses.replace(obj, box=far)
    noisy = dataclasses.replace(demo, keyframes=demo.keyframes[:-1] + (Scene(tuple(objs)),))
    assert snap_to_lattice(noisy).keyframes[-1].objects == last.objects
