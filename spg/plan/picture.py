"""A picture of a plan: what the best plan builds beside what the demonstration built."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Mapping

import numpy as np
from PIL import Image, ImageDraw

from spg.core.types import BlockSpec, Plan, Scene
from spg.demos.episode import Layout, run_episode
from spg.ground.alignment import moved_objects
from spg.ground.demonstration import Demonstration
from spg.lang import ConceptDef, parse_program
from spg.plan.api import PlanResult
from spg.sketch import SketchError, parse_instruction
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv, closeup_camera

PLAN_CONCEPT = "best_plan"


def plan_program(plan: Plan, name: str = PLAN_CONCEPT) -> str:
    """A plan as a straight-line SPG concept (so the interpreter, not Python, executes it).

    Every grounded action prints as its call (`move_head('top')`, `tower(3, objects)`).
    """
    lines = [f"def {name}(n, objects):"]
    lines.extend(f"    {a}" for a in plan.actions)
    if len(lines) == 1:
        lines.append("    pass")
    return "\n".join(lines) + "\n"


def _yaw(q: tuple[float, float, float, float]) -> float:
    """Yaw of a (mostly upright) quaternion."""
    return 2.0 * math.atan2(q[2], q[3])


def blocks_of(scene: Scene) -> tuple[BlockSpec, ...]:
    """A scene's objects as block specs at their current poses."""
    return tuple(
        BlockSpec(o.id, o.color, o.shape, o.pose.position, _yaw(o.pose.orientation)) for o in scene.objects
    )


def _filter_of(demo: Demonstration) -> tuple[str, str]:
    """The instruction's colour and shape (any/any when it does not parse)."""

    try:
        s = parse_instruction(demo.instruction)
        return s.color, s.shape
    except SketchError:
        return "any", "any"


def _frame(demo: Demonstration) -> tuple[tuple[float, float, float], float]:
    """Centre and extent (m) of what the demonstration built."""
    last = demo.keyframes[-1]
    ids = moved_objects(demo.initial, last, demo.edge) or [o.id for o in last.objects]
    pts = np.array([last.by_id(i).pose.position for i in ids])
    lo, hi = pts.min(axis=0) - demo.edge, pts.max(axis=0) + demo.edge
    centre = (lo + hi) / 2.0
    centre[2] = max(centre[2], demo.edge)
    return (float(centre[0]), float(centre[1]), float(centre[2])), float(np.max(hi - lo)) * 1.2


def plan_picture(
    demo: Demonstration,
    concepts: Mapping[str, ConceptDef],
    result: PlanResult,
    out_png: Path,
    config: WorldConfig = WorldConfig(),
    size: tuple[int, int] = (480, 360),
) -> Path:
    """Render the demonstration's last frame and the best plan's result side by side (PyBullet)."""

    centre, extent = _frame(demo)
    cam = closeup_camera(centre, extent, config.camera, width=size[0], height=size[1])
    panels = []
    with TabletopEnv(config) as env:
        env.reset(seed=demo.seed, blocks=blocks_of(demo.keyframes[-1]))
        panels.append(("demonstration (last keyframe)", env.render(camera=cam)[0]))
        if result.best is not None:
            (plan_def,) = parse_program(plan_program(result.best), known_concepts=concepts)
            color, shape = _filter_of(demo)
            run_episode(
                {**concepts, PLAN_CONCEPT: plan_def},
                f"{PLAN_CONCEPT}(1, filter('{color}', '{shape}'))",
                Layout(demo.start_head, blocks_of(demo.initial)),
                config,
                seed=demo.seed,
                env=env,
            )
            panels.append((f"best plan (reward {result.best.reward:.2f})", env.render(camera=cam)[0]))
    out = Path(out_png)
    out.parent.mkdir(parents=True, exist_ok=True)
    _side_by_side(panels, size).save(out)
    return out


def _side_by_side(panels: list[tuple[str, np.ndarray]], size: tuple[int, int]) -> Image.Image:
    """Panels next to each other with captions."""
    w, h = size
    canvas = Image.new("RGB", (w * len(panels), h + 24), "white")
    draw = ImageDraw.Draw(canvas)
    for i, (caption, rgb) in enumerate(panels):
        canvas.paste(Image.fromarray(rgb), (i * w, 24))
        draw.text((i * w + 8, 6), caption, fill="black")
    return canvas
