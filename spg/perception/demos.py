"""Images-only demonstrations made into keyframe scenes by perception, for the learner.

Each keyframe is detected and grounded on its own; object identity across keyframes comes from
matching: a block still where it was keeps its id; a block newly seen where none was is the
one that left its old place (the vanished block most alike in colour and shape); a block
hidden by a placement stays where it was last seen. Colour is the most probable word over
every keyframe that saw the block (summed log-probabilities). Shape is read the same way over
the keyframes where no block rests on it, when there are any: with a block on it, a lego
brick's studs are hidden and so, often, are a die's pips, and a block is always seen loose
before it is built on (a covered block's shape reads nothing the keyframes before did not).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Callable, Sequence

import numpy as np
import torch

from spg.core.types import Box, ObjectState, Pose, Scene, Vec3
from spg.demos.images_schema import is_images_only, load_images_demonstration
from spg.demos.schema import load_demonstration, load_keyframe_images
from spg.ground.demonstration import Demonstration, GeneratorInfo, ImagesDemonstration
from spg.perception.crops import crops_of
from spg.perception.detect import Detection, DetectorConfig
from spg.perception.grounding_net import Grounder
from spg.perception.models import DEFAULT_DETECTOR, DETECTORS
from spg.perception.support import is_covered
from spg.world.config import CameraConfig
from spg.world.geometry import Camera


@dataclass
class Track:
    """One block followed through the keyframes (mutable while tracking)."""

    id: int
    position: Vec3
    yaw: float
    color_sum: np.ndarray
    shape_sum: np.ndarray
    color_log: np.ndarray
    shape_log: np.ndarray
    seen: int = 1
    votes: int = 0
    history: list[tuple[Vec3, float]] = field(default_factory=list)
    covered_shape_log: np.ndarray | None = None
    """Summed shape log-probabilities of the keyframes where a block rested on it."""
    open_frames: int = 1
    """Keyframes that saw it with nothing on it (their shape log-probabilities are `shape_log`)."""

    @property
    def shape_scores(self) -> np.ndarray:
        """Summed shape log-probabilities: of the keyframes where nothing rested on it, if any."""
        if self.open_frames > 0 or self.covered_shape_log is None:
            return self.shape_log
        return self.covered_shape_log


@dataclass(frozen=True)
class SeenFrame:
    """One keyframe as perceived: detections, their crops (N, 5, 16, 16), colour / shape probabilities (N, words)."""

    detections: tuple[Detection, ...]
    crops: np.ndarray
    color_probs: np.ndarray
    shape_probs: np.ndarray


def perceive_frame(
    rgb: np.ndarray,
    depth: np.ndarray,
    camera: CameraConfig,
    edge: float,
    grounder: Grounder,
    detector: DetectorConfig,
    detector_name: str = DEFAULT_DETECTOR,
) -> SeenFrame:
    """Detect the blocks of one keyframe (the detector registered as `detector_name` in
    spg.perception.models.DETECTORS) and ground their colour and shape.

    A block known only because another stands on it (no pixel of it is seen) has no appearance:
    every word gets the same probability, 1 / (number of words), so `filter` never selects it.
    """
    dets = DETECTORS.get(detector_name)(depth, camera, edge, detector)
    crops = crops_of(rgb, depth, camera, edge, dets)
    cfg = grounder.config
    with torch.no_grad():
        if dets:
            cl, sl = grounder(torch.from_numpy(crops))
        else:
            cl, sl = torch.zeros(0, len(cfg.colors)), torch.zeros(0, len(cfg.shapes))
    pc, ps = torch.sigmoid(cl).numpy(), torch.sigmoid(sl).numpy()
    unseen = np.array([d.votes == 0 for d in dets], bool)
    pc[unseen], ps[unseen] = 1.0 / len(cfg.colors), 1.0 / len(cfg.shapes)
    return SeenFrame(dets, crops, pc, ps)


REVEALED = 2.0
"""How many times more pixels a block must show before its position is re-read where it was."""


def _similarity(t: Track, c: np.ndarray, s: np.ndarray) -> float:
    """How alike a track and a detection look (dot products of their word probabilities)."""
    return float(np.dot(t.color_sum / t.seen, c) * np.dot(t.shape_sum / t.seen, s))


def track_objects(frames: list[SeenFrame], edge: float) -> tuple[list[Track], list[list[int]]]:
    """Follow blocks through keyframes; every track's history holds one (position, yaw) per frame.

    Also returns, per frame, the track id of each detection.
    """
    tracks: list[Track] = []
    assigned: list[list[int]] = []
    for t, frame in enumerate(frames):
        ids = [-1] * len(frame.detections)
        dets = frame.detections
        covered = [is_covered(d.position, [o.position for o in dets], edge) for d in dets]
        taken_t: set[int] = set()
        taken_d: set[int] = set()
        pairs = sorted(
            (math.dist(tr.position, d.position), ti, di)
            for ti, tr in enumerate(tracks)
            for di, d in enumerate(dets)
        )
        for dist, ti, di in pairs:
            if dist > edge / 3.0:
                break
            if ti in taken_t or di in taken_d:
                continue
            taken_t.add(ti)
            taken_d.add(di)
            ids[di] = ti
            _observe(tracks[ti], dets[di], frame, di, moved=False, covered=covered[di])
        # newly seen blocks claim the vanished ones best-seen first: a sliver beside a block that
        # was just placed is likelier a stray cell than the block that moved
        for di in sorted(range(len(dets)), key=lambda k: -dets[k].votes):
            d = dets[di]
            if di in taken_d:
                continue
            vanished = [ti for ti in range(len(tracks)) if ti not in taken_t]
            if t > 0 and vanished:
                best = max(
                    vanished,
                    key=lambda ti: _similarity(tracks[ti], frame.color_probs[di], frame.shape_probs[di]),
                )
                taken_t.add(best)
                ids[di] = best
                _observe(tracks[best], d, frame, di, moved=True, covered=covered[di])
            else:
                shape_log = _log(frame.shape_probs[di])
                tr = Track(
                    len(tracks),
                    d.position,
                    d.yaw,
                    frame.color_probs[di].copy(),
                    frame.shape_probs[di].copy(),
                    _log(frame.color_probs[di]),
                    shape_log if not covered[di] else np.zeros_like(shape_log),
                    votes=d.votes,
                    covered_shape_log=shape_log.copy() if covered[di] else np.zeros_like(shape_log),
                    open_frames=0 if covered[di] else 1,
                )
                tr.history = [(d.position, d.yaw)] * t  # first seen now: assume it was there before
                tracks.append(tr)
                taken_t.add(len(tracks) - 1)
                ids[di] = len(tracks) - 1
        for tr in tracks:
            tr.history.append((tr.position, tr.yaw))
        assigned.append(ids)
    return tracks, assigned


def _observe(tr: Track, d: Detection, frame: SeenFrame, di: int, moved: bool, covered: bool) -> None:
    """Update a track with a detection of it.

    A block seen again where it was (`moved` False) keeps the position it had unless this
    detection has at least REVEALED times its pixels (a block in front of it was taken away):
    when a placement hides part of it or touches it, the part left is placed less exactly (it
    now shares a lattice with its new neighbour), and the block has not moved.
    """
    if moved or d.votes >= REVEALED * tr.votes:
        tr.position, tr.yaw, tr.votes = d.position, d.yaw, d.votes
    tr.color_sum += frame.color_probs[di]
    tr.shape_sum += frame.shape_probs[di]
    tr.color_log += _log(frame.color_probs[di])
    if covered:
        if tr.covered_shape_log is None:
            tr.covered_shape_log = np.zeros_like(tr.shape_log)
        tr.covered_shape_log += _log(frame.shape_probs[di])
    else:
        tr.shape_log += _log(frame.shape_probs[di])
        tr.open_frames += 1
    tr.seen += 1


def _log(p: np.ndarray) -> np.ndarray:
    """Log-probabilities, floored (a confident frame counts as strong evidence, an unsure one as weak)."""
    return np.log(np.clip(p, 1e-4, 1.0))


def head_start(box: Box, camera: CameraConfig, edge: float, iterations: int = 4) -> Vec3:
    """The 3-D head start whose block-sized box is `box` (backprojection, refined by re-projection)."""
    cam = Camera(camera)
    target = np.asarray(cam.backproject(box))
    p = target.copy()
    for _ in range(iterations):
        seen = np.asarray(cam.backproject(cam.box_of_block(tuple(p), edge)))
        p = p + (target - seen)
    return (float(p[0]), float(p[1]), float(p[2]))


def perceive_frames(
    demo: ImagesDemonstration, folder: Path, grounder: Grounder, detector: DetectorConfig = DetectorConfig()
) -> list[SeenFrame]:
    """Every keyframe of an images-only demonstration, detected and grounded."""
    out = []
    for images in demo.images:
        rgb, depth = load_keyframe_images(folder / "demo.json", images)
        out.append(perceive_frame(rgb, depth, demo.camera, demo.edge, grounder, detector))
    return out


SURE = 0.5
"""A block is of the instruction's colour (shape) word when the word's probability reaches this (filter's `sure`)."""


def named_color(instruction: str, colors: Sequence[str]) -> str | None:
    """The colour word the instruction names, if the network knows it (None: none, or unreadable)."""
    return _named(instruction, colors, "color")


def named_shape(instruction: str, shapes: Sequence[str]) -> str | None:
    """The shape word the instruction names, if the network knows it (None: none, or unreadable)."""
    return _named(instruction, shapes, "shape")


def _named(instruction: str, words: Sequence[str], kind: str) -> str | None:
    from spg.sketch import SketchError, parse_instruction

    try:
        word = getattr(parse_instruction(instruction), kind)
    except SketchError:
        return None
    return word if word in words else None


def track_color(tr: Track, colors: Sequence[str], named: str | None) -> str:
    """A track's colour word: the instruction's word when its probability over the keyframes (geometric
    mean) reaches SURE, as `filter` would select it; else the most probable word. Probabilities are
    independent per word, so a word learned after the others (a new colour) can be sure on a block
    whose older neighbour word, never shown it as a negative, is surer still."""
    if named is not None and math.exp(tr.color_log[colors.index(named)] / max(tr.seen, 1)) >= SURE:
        return named
    return colors[int(np.argmax(tr.color_log))]


def track_shape(tr: Track, shapes: Sequence[str], named: str | None) -> str:
    """A track's shape word, by the rule of `track_color` over the keyframes its shape is read from
    (`Track.shape_scores`): a shape word learned after the others is independent of them too."""
    scores = tr.shape_scores
    frames = tr.open_frames if tr.open_frames > 0 else max(tr.seen - tr.open_frames, 1)
    if named is not None and math.exp(scores[shapes.index(named)] / frames) >= SURE:
        return named
    return shapes[int(np.argmax(scores))]


def perceive_demonstration(
    demo: ImagesDemonstration, folder: Path, grounder: Grounder, detector: DetectorConfig = DetectorConfig()
) -> Demonstration:
    """The keyframe scenes of an images-only demonstration (its images beside `folder`/demo.json)."""
    frames = perceive_frames(demo, folder, grounder, detector)
    tracks, _ = track_objects(frames, demo.edge)
    cam = Camera(demo.camera)
    colors, shapes = grounder.config.colors, grounder.config.shapes
    named, named_s = named_color(demo.instruction, colors), named_shape(demo.instruction, shapes)
    words = {tr.id: (track_color(tr, colors, named), track_shape(tr, shapes, named_s)) for tr in tracks}
    scenes = []
    for t in range(len(frames)):
        objs = []
        for tr in tracks:
            pos, yaw = tr.history[t]
            q = (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))
            c, s = words[tr.id]
            objs.append(ObjectState(tr.id, c, s, cam.box_of_block(pos, demo.edge, q), Pose(pos, q)))
        scenes.append(Scene(tuple(objs)))
    gen = demo.generator
    return Demonstration(
        instruction=demo.instruction,
        start_head=head_start(demo.start_head_box, demo.camera, demo.edge),
        start_head_box=demo.start_head_box,
        edge=demo.edge,
        keyframes=tuple(scenes),
        images=demo.images,
        generator=None if gen is None else GeneratorInfo(gen.program_source, gen.call, (), gen.noise),
        seed=demo.seed,
    )


def demo_loader(grounder: Callable[[], Grounder]) -> Callable[[Path], Demonstration]:
    """A loader for either kind of demonstration file: images-only ones go through perception.

    `grounder` is called (once) the first time an images-only file needs it.
    """
    cache: list[Grounder] = []

    def load(path: Path) -> Demonstration:
        path = Path(path)
        if not is_images_only(path):
            return load_demonstration(path)
        if not cache:
            cache.append(grounder())
        return perceive_demonstration(load_images_demonstration(path), path.parent, cache[0])

    return load
