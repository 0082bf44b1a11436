"""The report's robot section: the Panda builds a small structure, shown as an animated GIF."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Callable

import numpy as np

from spg.concepts import paper_concepts
from spg.demos.episode import layout_for, run_episode
from spg.lang import parse_call
from spg.pipeline.report import ExtraSection
from spg.robot.pick_place import PandaPlacer
from spg.robot.registry import make_robot
from spg.robot.results import placement_fields
from spg.robot.video import VideoRecorder
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv, closeup_camera

CALL = "tower(3, filter('red', 'dice'))"


def robot_section(
    run_dir: Path, log: Callable[[str], None], call: str = CALL, seed: int = 3
) -> ExtraSection | None:
    """Build `call` with the Panda on a seeded scene; a GIF of it and each placement's grasp, error, duration."""
    log(f"the Panda builds {call} (video)")
    t0 = time.perf_counter()
    concepts, config = paper_concepts(), WorldConfig()
    camera = closeup_camera((0.0, 0.0, 0.15), 1.1, config.camera, width=256, height=192)
    recorder = VideoRecorder(camera, size=(256, 192))
    bot = make_robot("panda", on_frame=recorder)
    assert isinstance(bot.placer, PandaPlacer)
    bot.placer.frame_every = 48
    layout = layout_for(
        concepts, parse_call(call, concepts), np.random.default_rng(seed), config, region=bot.region
    )
    with TabletopEnv(config, placer=bot.placer) as env:
        result = run_episode(concepts, call, layout, config, seed=seed, env=env)
        sim = env.steps_simulated * config.time_step
    gif = recorder.write(run_dir / "robot" / "panda_build.gif", fps=10.0)
    rows = placement_fields(bot.placer.records, result.trace.placements)
    wall = time.perf_counter() - t0
    text = (
        f"{call} built by the Franka Panda (pybullet_data) in PyBullet: inverse kinematics, joint-space "
        "motion checked against the scene, a friction grasp by the two fingers (no constraint holds the "
        f"block), release, settle. {len(rows)} placements, "
        f"{sum(r.grasp.get('ok') is True for r in bot.placer.records)} grasped; "
        f"{sim:.1f} s simulated in {wall:.1f} s wall "
        f"(video included). {'Error: ' + result.error if result.error else ''}"
    )
    data = [
        {"object_id": p.object_id, **fields} for p, fields in zip(result.trace.placements, rows, strict=True)
    ]
    return ExtraSection("A robot arm builds it", text, images=(("the Panda at work (GIF)", gif),), data=data)
