"""The recording path shared by every demonstration: reset, place, keyframe, render, assemble.

Generated demonstrations (`spg.demos.generate`, a program executed through a SimBuilder) and
demonstrations made by hand (`spg.demos.record`, cells a person chose) are recorded the same
way: the scene is reset in PyBullet, every placement is followed by a settled, observed (and
rendered) keyframe, the finished structure must stand, and the keyframes become a
`Demonstration` with its images saved beside the JSON.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

import numpy as np

from spg.core.types import BlockSpec, Scene, Vec3
from spg.demos.noise import NoiseConfig, apply_recorded_noise
from spg.demos.schema import save_keyframe_images
from spg.ground.demonstration import Demonstration, GeneratorInfo
from spg.lang.builder import PlaceOutcome
from spg.world.tabletop import TabletopEnv

Frame = tuple[np.ndarray, np.ndarray]
PlaceCallback = Callable[[int, PlaceOutcome], None]


@dataclass(frozen=True)
class Recording:
    """What one recorded episode produced.

    frames: the settled scene before anything moved (S0) and after each placement (S1..Sg).
    pictures: the rendered (RGB, depth) pair of each frame; empty when not rendering.
    placed: object ids in placement order.
    """

    frames: tuple[Scene, ...]
    pictures: tuple[Frame, ...]
    placed: tuple[int, ...]


def record_episode(
    sim: TabletopEnv,
    seed: int,
    blocks: Sequence[BlockSpec],
    render: bool,
    drive: Callable[[PlaceCallback], None],
) -> Recording:
    """Reset `sim` with `blocks`, let `drive` place blocks, keyframe (and render) after each placement.

    sim: the PyBullet tabletop to record in (reset here).
    seed: recorded with the scene (the physics itself is deterministic).
    render: render an RGB-D pair for every keyframe.
    drive: does the placements; it must call the callback it is given after each one (a
        SimBuilder's `on_place` does).
    """
    frames = [sim.reset(seed, blocks)]
    pictures: list[Frame] = [sim.render()[:2]] if render else []
    placed: list[int] = []

    def on_place(obj_id: int, _outcome: PlaceOutcome) -> None:
        """Keyframe after a placement: observe (and render) the settled scene."""
        placed.append(obj_id)
        frames.append(sim.observe())
        if render:
            pictures.append(sim.render()[:2])

    drive(on_place)
    return Recording(tuple(frames), tuple(pictures), tuple(placed))


def structure_drift(sim: TabletopEnv) -> float | None:
    """The largest drift (m) of a placed block over half a second of physics, if beyond tolerance; else None."""
    drift = sim.stability_check(0.5)
    return drift if drift > sim.physics.disturb_tolerance * sim.config.edge else None


def assemble_demonstration(
    sim: TabletopEnv,
    recording: Recording,
    instruction: str,
    start: Vec3,
    seed: int,
    info: GeneratorInfo,
    image_dir: Path | None,
    noise: NoiseConfig = NoiseConfig(),
    rng: np.random.Generator | None = None,
    notes: Sequence[str] = (),
) -> Demonstration:
    """The Demonstration of a recording, with recorded noise applied and its images written.

    start: the head's start (world metres); its image box comes from `sim`'s camera.
    info: how the demonstration was made (diagnostics); `notes` and the noise notes are added.
    image_dir: the folder the keyframe PNGs go to (None: no images are written).
    rng: the random source of the noise (only needed when `noise` does something).
    """
    e = sim.config.edge
    demo = Demonstration(
        instruction=instruction,
        start_head=start,
        start_head_box=sim.camera.box_of_block(start, e),
        edge=e,
        keyframes=recording.frames,
        seed=seed,
    )
    pictures = list(recording.pictures)
    demo, more, dropped = apply_recorded_noise(
        demo, noise, list(recording.placed), rng if rng is not None else np.random.default_rng(seed)
    )
    if dropped is not None and pictures:
        del pictures[dropped]
    images = (
        tuple(save_keyframe_images(image_dir, i, rgb, d) for i, (rgb, d) in enumerate(pictures))
        if image_dir
        else ()
    )
    info = dataclasses.replace(info, noise="; ".join([*notes, *more, *([info.noise] if info.noise else [])]))
    return dataclasses.replace(demo, images=images, generator=info)
