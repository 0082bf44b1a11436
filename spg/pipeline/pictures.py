"""Pictures of built structures: a PyBullet close-up render when the simulator offers one, else
3-D voxels (matplotlib, no global state) of the cells the lattice execution filled, in block colours."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Iterable, Mapping, Sequence

import numpy as np
from PIL import Image

from spg.core.types import Vec3
from spg.demos.episode import EpisodeResult, Layout, layout_for, run_episode, run_lattice_episode
from spg.ground.demonstration import TaskSpec
from spg.lang import ConceptDef, parse_call
from spg.world.config import RGBA, CameraConfig, WorldConfig
from spg.world.tabletop import TabletopEnv, closeup_camera

SHAPE_EDGE = {"cube": "#222222", "dice": "#000000", "lego": "#444444"}


@dataclass(frozen=True)
class PictureConfig:
    """How to draw: world, whether to try the simulator's renderer, the scene seed, pixel size."""

    world: WorldConfig = field(default_factory=WorldConfig)
    physics: bool = True
    seed: int = 0
    width_px: int = 520
    height_px: int = 440
    n_distractors: int = 0
    # Seen from the front-right and above, so a column (towards the camera) and a tower differ.
    view: CameraConfig = field(
        default_factory=lambda: CameraConfig(eye=(0.45, -0.8, 1.3), target=(0.0, 0.0, 0.0))
    )


def _layout(concepts: Mapping[str, ConceptDef], call_text: str, config: PictureConfig) -> Layout:
    """A scene laid out for the call."""
    call = parse_call(call_text, concepts)
    return layout_for(concepts, call, np.random.default_rng(config.seed), config.world, config.n_distractors)


def _render_physics(
    concepts: Mapping[str, ConceptDef], call_text: str, out_png: Path, config: PictureConfig
) -> bool:
    """Build in PyBullet and save a close-up render; False if the renderer does not cooperate."""
    layout = _layout(concepts, call_text, config)
    env = TabletopEnv(config.world)
    try:
        result = run_episode(concepts, call_text, layout, config.world, config.seed, env)
        cells = [p.final for p in result.trace.placements]
        if not cells:
            return False
        rgb = _close_up(env, cells, config)
        Image.fromarray(np.asarray(rgb, dtype=np.uint8)[..., :3]).save(out_png)
        return True
    finally:
        env.close()


def _close_up(env: TabletopEnv, points: list[Vec3], config: PictureConfig) -> np.ndarray:
    """An RGB close-up (HxWx3) of the structure whose block centres (m) are `points`."""
    pts = np.asarray(points)
    cx, cy, cz = (float(v) for v in (pts.min(0) + pts.max(0)) / 2)
    extent = float(np.max(pts.max(0) - pts.min(0))) + 2 * config.world.edge
    cam = closeup_camera((cx, cy, cz), extent, config.view, config.width_px, config.height_px, margin=1.5)
    rgb = env.render(camera=cam)[0]
    return np.asarray(rgb)


def placed_blocks(
    result: EpisodeResult, start: Vec3, edge: float
) -> list[tuple[tuple[int, int, int], str, str, bool]]:
    """(cell, colour, shape, supported) of every placement, cells relative to the head start."""
    kinds = {o.id: (o.color, o.shape) for o in result.initial.objects}
    out = []
    for p in result.trace.placements:
        i, j, k = (int(round((p.final[a] - start[a]) / edge)) for a in range(3))
        color, shape = kinds.get(p.object_id, ("gray", "cube"))
        out.append(((i, j, k), color, shape, p.supported))
    return out


def voxel_picture(
    concepts: Mapping[str, ConceptDef], call_text: str, out_png: Path, config: PictureConfig
) -> Path:
    """Draw the lattice-executed structure as coloured voxels (unsupported ones translucent)."""
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    layout = _layout(concepts, call_text, config)
    result = run_lattice_episode(concepts, call_text, layout, config.world)
    blocks = placed_blocks(result, layout.start, config.world.edge)
    fig = Figure(figsize=(config.width_px / 100, config.height_px / 100), dpi=100)
    FigureCanvasAgg(fig)
    ax = fig.add_subplot(projection="3d")
    if blocks:
        cells = np.array([b[0] for b in blocks])
        lo = cells.min(0)
        lo[2] = 0
        shape = tuple(int(v) for v in cells.max(0) - lo + 1)
        filled = np.zeros(shape, dtype=bool)
        colors = np.zeros(shape + (4,))
        for cell, color, _, ok in blocks:
            idx = tuple(int(v) for v in np.array(cell) - lo)
            if min(idx) < 0:
                continue
            filled[idx] = True
            rgba = RGBA.get(color, (0.5, 0.5, 0.5, 1.0))
            colors[idx] = (*rgba[:3], 1.0 if ok else 0.3)
        ax.voxels(filled, facecolors=colors, edgecolor="#1a1a1a", linewidth=0.6)
        ax.set_box_aspect((max(shape[0], 1), max(shape[1], 1), max(shape[2], 1)))
        ax.set_xlim(0, shape[0])
        ax.set_ylim(0, shape[1])
        ax.set_zlim(0, shape[2])
    flat = not blocks or max(b[0][2] for b in blocks) == 0
    ax.view_init(elev=55 if flat else 24, azim=-62)
    ax.set_xlabel("x (right)")
    ax.set_ylabel("y (back)")
    ax.set_zlabel("z")
    for axis in (ax.xaxis, ax.yaxis, ax.zaxis):
        axis.set_ticklabels([])
    bad = sum(not b[3] for b in blocks)
    title = f"{call_text}\n{len(blocks)} blocks" + (f", {bad} unsupported (translucent)" if bad else "")
    if result.error:
        title += f"\nerror: {result.error[:60]}"
    ax.set_title(title, fontsize=9)
    fig.savefig(out_png, bbox_inches="tight")
    return out_png


def structure_picture(
    concepts: Mapping[str, ConceptDef],
    call_text: str,
    out_png: str | Path,
    config: PictureConfig = PictureConfig(),
) -> Path:
    """A PNG of the structure a call builds: a simulator close-up if available, else voxels."""
    out = Path(out_png)
    out.parent.mkdir(parents=True, exist_ok=True)
    if config.physics:
        try:
            if _render_physics(concepts, call_text, out, config):
                return out
        except Exception:  # noqa: BLE001 - the voxel picture is the documented fallback
            pass
    return voxel_picture(concepts, call_text, out, config)


PICTURE_LOOKS: tuple[tuple[str, str], ...] = (
    ("red", "cube"),
    ("blue", "lego"),
    ("yellow", "dice"),
    ("green", "cube"),
    ("orange", "lego"),
    ("purple", "dice"),
    ("cyan", "cube"),
    ("magenta", "lego"),
    ("white", "dice"),
)


def concept_pictures(
    concepts: Mapping[str, ConceptDef],
    names: Iterable[str],
    out_dir: str | Path,
    sizes: tuple[int, ...] = (4, 8),
    config: PictureConfig = PictureConfig(),
    looks: Sequence[tuple[str, str]] = PICTURE_LOOKS,
) -> dict[str, Path]:
    """Pictures of each named concept at each size (default: in-distribution 4, OOD 8).

    Concepts cycle through `looks` (colour, block type) so every block type appears.
    """
    out: dict[str, Path] = {}
    for i, name in enumerate(n for n in names if n in concepts):
        color, shape = looks[i % len(looks)]
        for s in sizes:
            call = TaskSpec(name, (s,), color, shape).call_text()
            out[f"{name}({s})"] = structure_picture(concepts, call, Path(out_dir) / f"{name}_{s}.png", config)
    return out
