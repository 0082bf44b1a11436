"""The closed loop measured: the agent of `spg do --perception` on the paper's instructions and goal scenes,
and a block knocked off mid-build, noticed on the next image and put back (report and benchmark).

Every run acts on what the camera sees (spg.agent.perceived_run); `checks` are judged on the
simulator's final scene, `checks_perceived` on the last image.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable, Mapping, Sequence

import numpy as np

from spg.agent.agent import Surroundings, do_instruction
from spg.core.errors import SpgError
from spg.goal.scenarios import faulty_tower, row_to_staircase
from spg.lang import ConceptDef
from spg.perception.acting import Disturb, nudge_last, sight_of
from spg.perception.grounding_net import Grounder
from spg.pipeline.sections.instruction_following import PAPER_EXAMPLES
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv, closeup_camera

ARM_SHIFT = -0.47
"""How far (m, along y) the goal scenes move for an arm whose base stands at the table's centre."""


@dataclass(frozen=True)
class LoopRun:
    """One instruction followed by sight: whether every check held on the truth and on the image."""

    name: str
    robot: str
    ok: bool
    checks: int
    checks_true: int
    checks_seen: int
    moves: int
    repairs: int
    error: str = ""

    def to_json(self) -> dict[str, Any]:
        """For the report's data."""
        return dict(self.__dict__)


def _run(
    name: str,
    text: str,
    concepts: Mapping[str, ConceptDef],
    grounder: Grounder,
    seed: int,
    robot: str = "teleport",
    surroundings: Surroundings | None = None,
    at: tuple[float, float] | None = None,
    disturb: Disturb | None = None,
    png: Path | None = None,
    goal_grounding: str = "neural",
    neural_dir: Path | None = None,
) -> LoopRun:
    from spg.robot.registry import make_robot

    bot = make_robot(robot) if robot != "teleport" else None
    try:
        out = do_instruction(
            text,
            concepts,
            surroundings,
            seed=seed,
            at=at,
            png=png,
            perceive=sight_of(grounder, disturb=disturb),
            robot=bot,
            planner_grounding=goal_grounding,
            neural_dir=neural_dir,
        )
    except SpgError as err:
        return LoopRun(name, robot, False, 0, 0, 0, 0, 0, str(err))
    data = out.result(seed)
    return LoopRun(
        name,
        robot,
        out.ok,
        len(out.checks),
        sum(c.satisfied for c in out.checks),
        sum(c.satisfied for c in out.checks_perceived),
        len(data["moves"]),
        len(data["repairs"]),
        out.error,
    )


def paper_runs(
    concepts: Mapping[str, ConceptDef],
    grounder: Grounder,
    robots: Sequence[str] = ("teleport",),
    neural_dir: Path | None = None,
) -> list[LoopRun]:
    """The paper's three constrained instructions (seeds 1-3, as the report's section) and its two
    goal-planning scenes, followed by sight, with each robot."""
    world = WorldConfig()
    tower, row = faulty_tower(world), row_to_staircase(world)
    runs = []
    for robot in robots:
        # an arm stands at the table's centre: its scenes are laid out in front of it, within reach
        dy = 0.0 if robot == "teleport" else ARM_SHIFT
        moved = [
            tuple(
                dataclasses.replace(b, position=(b.position[0], b.position[1] + dy, b.position[2]))
                for b in sc.blocks
            )
            for sc in (tower, row)
        ]
        for i, text in enumerate(PAPER_EXAMPLES, start=1):
            runs.append(_run(f"λ{i}", text, concepts, grounder, i, robot, neural_dir=neural_dir))
        runs.append(
            _run(
                "repair a tower",
                "build a tower of size 3 using red cubes",
                concepts,
                grounder,
                0,
                robot,
                Surroundings(moved[0], world),
                at=(0.0, dy),
                neural_dir=neural_dir,
            )
        )
        runs.append(
            _run(
                "a staircase from a row",
                "build a staircase of size 3 using magenta dice",
                concepts,
                grounder,
                0,
                robot,
                Surroundings(moved[1], world),
                neural_dir=neural_dir,
            )
        )
    return runs


@dataclass(frozen=True)
class NudgeReport:
    """Towers built by sight with the block just placed knocked off mid-build: how many were put right."""

    runs: int
    noticed: int
    repaired: int
    ok: int
    figure: str

    def to_json(self) -> dict[str, Any]:
        """For the report's data."""
        return dict(self.__dict__)


def _snapshot(env: TabletopEnv, path: Path) -> None:
    from PIL import Image

    pts = np.array([env.position(i) for i in env.placed])  # the world's test hook: where it all is
    lo, hi = pts.min(axis=0) - env.config.edge, pts.max(axis=0) + env.config.edge
    c = (lo + hi) / 2
    centre = (float(c[0]), float(c[1]), float(max(c[2], env.config.edge)))
    cam = closeup_camera(centre, float(np.max(hi - lo)) * 1.2, env.config.camera, width=480, height=360)
    path.parent.mkdir(parents=True, exist_ok=True)
    Image.fromarray(env.render(camera=cam)[0]).save(path)


def nudge_experiment(
    concepts: Mapping[str, ConceptDef],
    grounder: Grounder,
    out_dir: Path,
    seeds: Sequence[int] = range(5),
    size: int = 4,
    log: Callable[[str], None] = lambda _m: None,
) -> NudgeReport:
    """Build towers of `size` red cubes by sight on random scenes; after the second-to-last placement the
    block just placed is pushed off (spg.perception.acting.nudge_last). The figure shows the first run:
    the scene right after the push, and the tower as finished."""
    noticed = repaired = ok = 0
    figure = out_dir / "closed_loop.png"
    nudged, final = out_dir / "nudged.png", out_dir / "repaired.png"
    for k, seed in enumerate(seeds):
        push = nudge_last(size - 1)

        def disturb(env: TabletopEnv, n: int, push: Disturb = push, first: bool = k == 0) -> None:
            push(env, n)
            if n == size - 1 and first:
                _snapshot(env, nudged)

        log(f"closed loop: tower of {size}, knocked at placement {size - 1}, seed {seed}")
        text = f"build a tower of size {size} using red cubes"
        png = final if k == 0 else None
        run = _run("nudge", text, concepts, grounder, seed, disturb=disturb, png=png)
        noticed += run.repairs > 0
        repaired += run.repairs > 0 and run.ok
        ok += run.ok
    if nudged.is_file() and final.is_file():
        _two_panels((nudged, final), figure, size)
    return NudgeReport(len(seeds), noticed, repaired, ok, str(figure))


def _two_panels(images: tuple[Path, Path], figure: Path, size: int) -> None:
    """The figure: right after the push | the finished tower."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from PIL import Image

    titles = (f"placement {size - 1} knocked off", "seen on the next image, put back")
    fig, axes = plt.subplots(1, 2, figsize=(9.6, 3.8))
    for ax, path, title in zip(axes, images, titles):
        ax.imshow(np.asarray(Image.open(path)))
        ax.set_title(title)
        ax.axis("off")
    fig.tight_layout()
    figure.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(figure, dpi=100)
    plt.close(fig)
