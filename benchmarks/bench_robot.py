"""Benchmark the arm: the 15 paper concepts at sizes 3-5 built by the Panda vs by teleporting.

Per cell (concept, size), one scene laid out within the arm's reach; the same call runs on it
twice in PyBullet: blocks teleported (the fast path), and picked and placed by the Panda.
Prints per cell whether the arm filled the same cells as teleporting (every placed block within
0.15 edge of the teleported one), the share of placements that succeeded first time (grasp on
the first attempt and the block standing where it was put), the mean placement error, and
simulated vs wall seconds per block (faster than real time when wall < simulated). Totals over
all placements at the end.

    .venv/bin/python benchmarks/bench_robot.py [--sizes 3,4,5] [--concepts tower,row] [--seed 0]
"""

from __future__ import annotations

import argparse
import math
import time

import numpy as np
from rich.console import Console
from rich.table import Table
from rich.text import Text

from spg.concepts import CURRICULUM, paper_concepts
from spg.demos.episode import layout_for, run_episode
from spg.ground.demonstration import TaskSpec
from spg.lang import parse_call
from spg.robot.pick_place import PandaPlacer
from spg.robot.registry import make_robot
from spg.world.tabletop import TabletopEnv


def main() -> None:
    """Run every cell and print the table and the totals."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="3,4,5")
    ap.add_argument("--concepts", default=",".join(CURRICULUM))
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    concepts = paper_concepts()
    console = Console(markup=False)  # error messages print as they are (brackets too)
    table = Table(title="The Panda builds the paper's concepts (PyBullet, 1/240 s steps, 2 sub-steps)")
    for col in ("cell", "blocks", "same", "1st try", "err mm", "sim s/blk", "wall s/blk", "tele s/blk"):
        table.add_column(col, justify="right")
    tot = dict(blocks=0, first=0, same=0, cells=0, sim=0.0, wall=0.0, tele=0.0, err=[])
    bot = make_robot("panda")
    assert isinstance(bot.placer, PandaPlacer)
    with TabletopEnv() as tele_env, TabletopEnv(placer=bot.placer) as arm_env:
        for concept in args.concepts.split(","):
            for size in (int(s) for s in args.sizes.split(",")):
                call = TaskSpec(concept, (size,), "blue", "lego").call_text()
                rng = np.random.default_rng(1000 * args.seed + 10 * CURRICULUM.index(concept) + size)
                layout = layout_for(concepts, parse_call(call, concepts), rng, region=bot.region)
                t0 = time.perf_counter()
                ref = run_episode(concepts, call, layout, env=tele_env, seed=args.seed)
                t1 = time.perf_counter()
                s0 = arm_env.steps_simulated
                got = run_episode(concepts, call, layout, env=arm_env, seed=args.seed)
                wall = time.perf_counter() - t1
                sim = (arm_env.steps_simulated - s0) * arm_env.config.time_step
                n = len(ref.trace.placements)
                records = {r.object_id: r for r in bot.placer.records}
                first = sum(
                    p.supported
                    and p.object_id in records
                    and bool(records[p.object_id].grasp.get("first_try"))
                    for p in got.trace.placements
                )
                finals = {p.object_id: p.final for p in got.trace.placements}
                same = (
                    not got.error
                    and len(finals) == n
                    and all(
                        p.object_id in finals and math.dist(finals[p.object_id], p.final) < 0.15 * 0.05
                        for p in ref.trace.placements
                    )
                )
                errs = [1000 * math.dist(p.final, p.target) for p in got.trace.placements]
                tot["blocks"] += n
                tot["first"] += first
                tot["same"] += int(same)
                tot["cells"] += 1
                tot["sim"] += sim
                tot["wall"] += wall
                tot["tele"] += t1 - t0
                tot["err"] += errs  # type: ignore[operator]
                table.add_row(
                    f"{concept}({size})",
                    str(n),
                    "yes" if same else Text("no", style="red"),
                    f"{first}/{n}",
                    f"{np.mean(errs):.1f}" if errs else "-",
                    f"{sim / max(n, 1):.2f}",
                    f"{wall / max(n, 1):.2f}",
                    f"{(t1 - t0) / max(n, 1):.3f}",
                )
                if got.error:
                    console.print(f"  {concept}({size}): {got.error}", highlight=False)
                for p in got.trace.placements:
                    if not p.supported:
                        console.print(f"  {concept}({size}) block {p.object_id}: {p.reason}", highlight=False)
                for r in bot.placer.records:
                    if not r.grasp.get("first_try"):
                        why = r.grasp.get("retried_after") or r.grasp.get("reasons")
                        console.print(f"  {concept}({size}) block {r.object_id}: {why}", highlight=False)
    console.print(table)
    b = max(tot["blocks"], 1)
    console.print(
        f"cells with the same structure as teleporting: {tot['same']}/{tot['cells']}\n"
        f"placements that succeeded first time: {tot['first']}/{tot['blocks']} = {100 * tot['first'] / b:.1f} %\n"
        f"placement error: mean {np.mean(tot['err']):.2f} mm, max {np.max(tot['err']):.2f} mm\n"
        f"per block: {tot['sim'] / b:.2f} s simulated, {tot['wall'] / b:.2f} s wall with the arm "
        f"({tot['sim'] / max(tot['wall'], 1e-9):.1f}x real time); teleporting {tot['tele'] / b:.3f} s wall"
    )


if __name__ == "__main__":
    main()
