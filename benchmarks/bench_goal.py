"""Benchmark: goal-conditioned planning time on scenes of 10, 30 and 60 blocks; neural vs analytic groundings.

    .venv/bin/python benchmarks/bench_goal.py [--repeats R] [--neural-dir DIR] [--json]

Each scene holds a faulty staircase of 3 red cubes (a green cube in its second step, a red cube
on it), spare red cubes and distractors up to the block count; the goal is staircase(3) of red
cubes, relational. Times are the median of R runs of plan_to_goal (target: under 1 s for 30
blocks on 2 cores). Baseline in the same run: exhaustive breadth-first search on the same
problem. Agreement: the on-table classifier against the analytic check on positions over and
beyond the table at levels 0-2; VAE samples: share on the table and free (analytic 3-D check),
and agreement of the paper's 2-D box-overlap freeness with the 3-D check.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from spg.concepts import paper_concepts  # noqa: E402
from spg.core.types import BlockSpec  # noqa: E402
from spg.goal import GoalConfig, goal_from_call, make_grounding, plan_to_goal  # noqa: E402
from spg.goal.planner import search_problems  # noqa: E402
from spg.goal.search import breadth_first  # noqa: E402
from spg.neural.boxes import boxes_of_blocks, overlaps_any  # noqa: E402
from spg.world.config import WorldConfig  # noqa: E402
from spg.world.geometry import Camera  # noqa: E402
from spg.world.scenes import scatter_blocks  # noqa: E402

CALL = "staircase(3, filter('red', 'cube'))"


def scene(n_blocks: int, seed: int = 0, world: WorldConfig = WorldConfig()) -> list[BlockSpec]:
    """A faulty staircase at the origin, 3 spare red cubes, distractors up to n_blocks."""
    e = world.edge
    cells = [(0, 0, 0), (1, 0, 0), (1, 0, 1), (2, 0, 0), (2, 0, 1), (2, 0, 2)]
    colors = ["red", "red", "green", "red", "red", "red"]
    blocks = [
        BlockSpec(i, c, "cube", (x * e, y * e, (z + 0.5) * e))
        for i, ((x, y, z), c) in enumerate(zip(cells, colors))
    ]
    blocks.append(BlockSpec(6, "red", "cube", (e, 0.0, 2.5 * e)))  # on the green cube
    rng = np.random.default_rng(seed)
    kinds = [("red", "cube")] * 3 + [(str(rng.choice(["blue", "yellow", "white"])), "dice")] * (n_blocks - 10)
    keep = [(x * e, 0.0, 0.0) for x in range(-1, 4)]
    blocks += scatter_blocks(rng, world, kinds, keep, first_id=7)
    return blocks


def time_planning(n: int, repeats: int, config: GoalConfig) -> dict[str, float]:
    """Median planning seconds and plan length on the n-block scene."""
    goal = goal_from_call(paper_concepts(), CALL, config.world.edge)
    blocks = scene(n)
    grounding = make_grounding(config.grounding, config.world, config.neural_dir)
    times, moves = [], 0
    for _ in range(repeats):
        t = time.perf_counter()
        plan = plan_to_goal(blocks, goal, config, grounding)
        times.append(time.perf_counter() - t)
        moves = len(plan.moves)
    return {"blocks": n, "seconds": statistics.median(times), "moves": moves}


def bfs_baseline(n: int, config: GoalConfig) -> dict[str, float]:
    """Exhaustive breadth-first search over every placement of the same problem."""
    goal = goal_from_call(paper_concepts(), CALL, config.world.edge)
    g = make_grounding("analytic", config.world)
    t = time.perf_counter()
    lengths = [
        len(r.steps)
        for _p, prob in search_problems(scene(n), goal, config, g)
        if (r := breadth_first(prob, max_depth=7)) is not None
    ]
    return {"blocks": n, "seconds": time.perf_counter() - t, "moves": min(lengths) if lengths else -1}


def agreement(neural_dir: Path | None, world: WorldConfig = WorldConfig()) -> dict[str, float]:
    """On-table classifier and VAE samples against their analytic checks."""
    neural = make_grounding("neural", world, neural_dir)
    analytic = make_grounding("analytic", world)
    rng = np.random.default_rng(0)
    e = world.edge
    n = 3000
    pos = np.stack(
        [
            rng.uniform(-1.1 * world.table_half_x, 1.1 * world.table_half_x, n),
            rng.uniform(-1.1 * world.table_half_y, 1.1 * world.table_half_y, n),
            (rng.integers(0, 3, n) + 0.5) * e,
        ],
        axis=1,
    )
    nt, at = neural.on_table(pos), analytic.on_table(pos)
    samples = neural.sample_table(1024, np.random.default_rng(1))
    blocks = scene(30)
    occ = np.array([b.position for b in blocks])
    free3d = np.min(np.linalg.norm(samples[:, None, :2] - occ[None, :, :2], axis=2), axis=1) >= e
    cam = Camera(world.camera)
    occ_boxes = boxes_of_blocks(cam, occ, e, np.array([b.yaw for b in blocks]))
    free2d = ~overlaps_any(boxes_of_blocks(cam, samples, e), occ_boxes)
    return {
        "on_table_agreement": float(np.mean(nt == at)),
        "on_table_precision": float(np.mean(at[nt])) if nt.any() else float("nan"),
        "on_table_recall": float(np.mean(nt[at])) if at.any() else float("nan"),
        "vae_on_table_share": float(np.mean(analytic.on_table(samples))),
        "vae_free_share_30_blocks": float(np.mean(free3d)),
        "box_vs_3d_freeness_agreement": float(np.mean(free2d == free3d)),
    }


def main(argv: list[str] | None = None) -> int:
    """Run the benchmark and print its numbers."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--neural-dir", type=Path, default=None, help="checkpoints (default: $SPG_NEURAL_DIR)")
    ap.add_argument("--json", action="store_true")
    args = ap.parse_args(argv)
    analytic = GoalConfig()
    neural = GoalConfig(grounding="neural", neural_dir=args.neural_dir)
    make_grounding("neural", neural.world, args.neural_dir)  # load once, outside the timings
    out = {
        "analytic": [time_planning(n, args.repeats, analytic) for n in (10, 30, 60)],
        "neural": [time_planning(n, args.repeats, neural) for n in (10, 30, 60)],
        "bfs_baseline": [bfs_baseline(10, analytic)],
        "agreement": agreement(args.neural_dir),
    }
    if args.json:
        print(json.dumps(out, indent=2))
        return 0
    print(f"planning time (median of {args.repeats}), staircase(3) repair, relational:")
    print(f"{'blocks':>6} {'analytic s':>11} {'neural s':>9} {'moves':>6}")
    for a, nr in zip(out["analytic"], out["neural"]):
        print(f"{a['blocks']:6d} {a['seconds']:11.3f} {nr['seconds']:9.3f} {a['moves']:6d}")
    b = out["bfs_baseline"][0]
    print(f"baseline: exhaustive breadth-first, 10 blocks: {b['seconds']:.3f} s, {b['moves']} moves")
    print("groundings against their analytic checks:")
    for k, v in out["agreement"].items():
        print(f"  {k:32s} {v:.3f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
