"""The "Goal-conditioned planning" section of the `spg demo` report: the paper's two scenarios.

Fig. "Integrating a neuro-symbolic planner": a tower with a wrong green cube repaired by
unstacking and restacking, and a staircase finished from a row by layering rows upon rows.
Each is planned from the scene as it is, executed in PyBullet, and shown before / after.
"""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Mapping

import numpy as np
from PIL import Image

from spg.concepts import paper_concepts
from spg.core.types import Vec3
from spg.goal.execute import execute_plan
from spg.goal.from_program import goal_from_call
from spg.goal.planner import plan_to_goal
from spg.goal.scenarios import Scenario, faulty_tower, row_to_staircase
from spg.goal.types import GoalConfig
from spg.lang import ConceptDef
from spg.library import load_library
from spg.neural.checkpoints import CheckpointError, load_modules
from spg.neural.planner_modules import default_dir
from spg.pipeline.report import ExtraSection
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv, closeup_camera


def _frame(env: TabletopEnv, points: list[Vec3], world: WorldConfig, size: tuple[int, int]) -> np.ndarray:
    """A close-up render framing the given points (m)."""
    pts = np.array(points, float).reshape(-1, 3)
    lo, hi = pts.min(axis=0) - world.edge, pts.max(axis=0) + world.edge
    c = (lo + hi) / 2
    cam = closeup_camera(
        (float(c[0]), float(c[1]), float(max(c[2], world.edge))),
        float(np.max(hi - lo)) * 1.1,
        world.camera,
        width=size[0],
        height=size[1],
    )
    return env.render(camera=cam)[0]


def run_scenario(
    scenario: Scenario, concepts: Mapping[str, ConceptDef], out_png: Path, config: GoalConfig = GoalConfig()
) -> tuple[list[str], dict[str, object]]:
    """Plan and execute one scenario; a before | after picture at `out_png`; report lines and data."""
    world = config.world
    goal = goal_from_call(concepts, scenario.call, world.edge, scenario.anchor)
    plan = plan_to_goal(scenario.blocks, goal, config)
    points = [b.position for b in scenario.blocks] + [m.target for m in plan.moves]
    with TabletopEnv(world) as env:
        env.reset(seed=0, blocks=scenario.blocks)
        before = _frame(env, points, world, (480, 360))
        report = execute_plan(env, plan, config)
        after = _frame(env, points, world, (480, 360))
    out_png.parent.mkdir(parents=True, exist_ok=True)
    gap = np.full((before.shape[0], 8, 3), 255, np.uint8)
    Image.fromarray(np.concatenate([before, gap, after], axis=1)).save(out_png)
    where = "anchored at its base" if scenario.anchor is not None else "relational (anywhere on the table)"
    lines = [
        f"{scenario.name}: {scenario.caption}",
        f"   goal {scenario.call}, {where}; {len(goal.slots)} slots, {len(plan.relations)} goal relations",
        f"   reused in place: {', '.join(map(str, plan.reused)) or 'none'}; relevant objects O': "
        f"{', '.join(map(str, plan.relevant))}",
        f"   plan ({len(plan.moves)} moves, {plan.seconds * 1000:.0f} ms, {plan.expansions} expansions):",
    ]
    lines += [f"     {i}. {m.words}" for i, m in enumerate(plan.moves, start=1)]
    ok = report.goal_satisfied
    lines.append(
        f"   executed in PyBullet: {'goal holds on the settled scene' if ok else 'FAILED: ' + report.error}"
    )
    lines.append("")
    data = {
        "scenario": scenario.name,
        "call": scenario.call,
        "moves": [m.to_json() | {"words": m.words} for m in plan.moves],
        "planning_seconds": plan.seconds,
        "expansions": plan.expansions,
        "goal_satisfied": ok,
    }
    return lines, data


def goal_planning_section(run_dir: Path, log: Callable[[str], None]) -> ExtraSection | None:
    """The paper's two goal-conditioned scenarios, with the concepts learned in the run when present.

    run_dir: the main job's folder (library_I.json is used if it exists); log: progress messages.
    """
    lib_path = Path(run_dir) / "library_I.json"
    concepts = load_library(lib_path).concepts() if lib_path.exists() else paper_concepts()
    source = "the learned library of Dataset I" if lib_path.exists() else "the paper's programs"
    try:  # the main job has loaded (or pre-trained) them already; never train here
        load_modules(default_dir())
        config, grounded = GoalConfig(grounding="neural"), "the pre-trained on-table classifier and VAE"
    except CheckpointError:
        config, grounded = GoalConfig(), "the analytic checks (no pre-trained checkpoints found)"
    lines = [
        'Goal-conditioned planning from the scene as it is (paper App. "Goal-conditioned Planning with Learnt '
        f"Concepts\"), with {source}: the concept's program, executed on the lattice, gives the goal's scene "
        "graph; A* over scene graphs (heuristic: missing goal relations, greedy pruning, relevant-object set) "
        f"plans move(rel, a, b) and place-random, grounded by {grounded}; every move is executed in PyBullet. "
        "Pictures: before | after.",
        "",
    ]
    images: list[tuple[str, Path]] = []
    data = []
    for k, scenario in enumerate((faulty_tower(), row_to_staircase()), start=1):
        log(f"goal-conditioned planning: {scenario.name}")
        png = Path(run_dir) / "goal" / f"scenario{k}.png"
        more, d = run_scenario(scenario, concepts, png, config)
        lines += more
        data.append(d)
        images.append((f"{scenario.name}: before | after", png))
    return ExtraSection("Goal-conditioned planning", "\n".join(lines), tuple(images), data, preformatted=True)
