"""Benchmark `spg do`: parse / solve / execute time of the paper's three instructions, and Z3 at scale.

Prints, per paper example (paper §5, Q4), the time to read the instruction, ground it (of which
Z3's solve), execute it in PyBullet and re-check it; then Z3's time on the λ1 constraints over
staircases of 28 and 36 blocks (sizes 7 and 8, the nearest to 30) in a 100-block scene
(target: under 100 ms for about 30 blocks), median of several runs.

    .venv/bin/python benchmarks/bench_do.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import statistics
import time

from rich.console import Console
from rich.table import Table

from spg.agent.agent import do_instruction
from spg.agent.find_size import SceneBlock
from spg.agent.reading import read_instruction
from spg.agent.slots import concept_slots
from spg.agent.solver import solve
from spg.concepts import paper_concepts
from spg.pipeline.sections.instruction_following import PAPER_EXAMPLES


def main() -> None:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=5)
    args = ap.parse_args()
    concepts = paper_concepts()
    con = Console()
    read_instruction(PAPER_EXAMPLES[2])  # compile the grammars once (reported separately below)
    table = Table(title="spg do on the paper's instructions (PyBullet execution)")
    for col in (
        "example",
        "parse ms",
        "ground ms",
        "of which Z3 ms",
        "execute s",
        "check ms",
        "blocks",
        "checks",
    ):
        table.add_column(col, justify="right")
    for i, text in enumerate(PAPER_EXAMPLES, start=1):
        out = do_instruction(text, concepts, seed=i)
        t = out.timings
        ok = sum(c.satisfied for c in out.checks)
        table.add_row(
            f"λ{i}",
            f"{t['parse'] * 1000:.0f}",
            f"{t['ground'] * 1000:.0f}",
            f"{t['solve'] * 1000:.0f}",
            f"{t['execute']:.2f}",
            f"{t['check'] * 1000:.0f}",
            str(len(out.execution.placements)),
            f"{ok}/{len(out.checks)}",
        )
    con.print(table)

    colours = ["red", "green", "blue", "yellow"]
    shapes = ["cube", "dice", "lego"]
    scene = [SceneBlock(i, colours[i % 4], shapes[(i // 4) % 3], (0.0, 0.0, 0.0)) for i in range(100)]
    reading = read_instruction(PAPER_EXAMPLES[0])
    z3_table = Table(
        title="Z3: λ1's constraints on a large staircase, 100-block scene (target < 100 ms at ~30)"
    )
    for col in ("size", "blocks", "median ms", "min ms", "max ms"):
        z3_table.add_column(col, justify="right")
    for size in (7, 8):
        slots = concept_slots(concepts, "staircase", (size,), 0.05)
        times = []
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            solve(slots, reading.constraints, scene, f"a staircase of size {size}")
            times.append((time.perf_counter() - t0) * 1000)
        z3_table.add_row(
            str(size),
            str(len(slots)),
            f"{statistics.median(times):.1f}",
            f"{min(times):.1f}",
            f"{max(times):.1f}",
        )
    con.print(z3_table)

    t0 = time.perf_counter()
    for text in PAPER_EXAMPLES:
        read_instruction(text)
    con.print(
        f"reading the three instructions again (grammars compiled): {(time.perf_counter() - t0) * 1000:.0f} ms"
    )


if __name__ == "__main__":
    main()
