"""Benchmark the plan search on Dataset-I-like lattice demonstrations (15 concepts x sizes 3, 4, 5).

Each concept is planned with the library of the concepts before it in the curriculum (continual
learning). Prints, per concept and variant: demos explained, tree expansions, wall time,
expansions/s and model transitions/s; then the totals over all 45 demonstrations.

    .venv/bin/python benchmarks/bench_plan.py [--expansions 5000] [--variants mcts+l+p,mcts+l-p,mcts-l+p]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from spg.concepts import CURRICULUM, paper_concepts
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.plan import VARIANTS, MacroTable, PlanConfig, plan_demonstration

SIZES = (3, 4, 5)


def demos_for(concepts: dict, concept: str, seed: int) -> list[Demonstration]:
    """One lattice demonstration per size, with distractors."""
    rng = np.random.default_rng(seed)
    return [lattice_demo(concepts, TaskSpec(concept, (s,), "red", "cube"), rng) for s in SIZES]


def main() -> None:
    """Run the benchmark and print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--expansions", type=int, default=5000)
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    variants = args.variants.split(",")
    full = paper_concepts()
    libs, tables, demos = {}, {}, {}
    t0 = time.perf_counter()
    for i, c in enumerate(CURRICULUM):
        libs[c] = {n: full[n] for n in CURRICULUM[:i]}
        tables[c] = MacroTable(libs[c], 0.05)
        demos[c] = demos_for(full, c, args.seed + i)
        for n in tables[c].names:  # footprints for the largest demo of this concept
            tables[c].sized(n, max(len(d.keyframes) - 1 for d in demos[c]))
    print(f"macro footprints precomputed in {time.perf_counter() - t0:.2f} s (once per library)\n")
    head = f"{'concept':20s}" + "".join(f" | {v:^42s}" for v in variants)
    sub = f"{'':20s}" + "".join(
        f" | {'ok':>3s} {'exp':>6s} {'time s':>7s} {'exp/s':>8s} {'trans/s':>8s}" + " " * 5 for _ in variants
    )
    print(head)
    print(sub)
    totals = {v: [0, 0, 0.0, 0] for v in variants}
    for c in CURRICULUM:
        row = f"{c:20s}"
        for v in variants:
            cfg = PlanConfig(variant=v, expansions=args.expansions, seed=args.seed)
            ok = exp = trans = 0
            wall = 0.0
            for d in demos[c]:
                r = plan_demonstration(d, libs[c], cfg, macros=tables[c])
                ok += r.explained
                exp += r.expansions
                trans += r.transitions
                wall += r.wall_time
            t = totals[v]
            t[0] += ok
            t[1] += exp
            t[2] += wall
            t[3] += trans
            row += f" | {ok:>2d}/3 {exp:>6d} {wall:>7.3f} {exp / wall:>8.0f} {trans / wall:>8.0f}     "
        print(row)
    print()
    for v in variants:
        ok, exp, wall, trans = totals[v]
        n = 3 * len(CURRICULUM)
        print(
            f"{v:10s} explained {ok}/{n} demos, {exp} expansions, {wall:.2f} s total "
            f"({exp / wall:.0f} expansions/s, {trans / wall:.0f} transitions/s)"
        )


if __name__ == "__main__":
    main()
