"""The report section "Taught by showing": concepts demonstrated by cells only, learned, executed larger.

`tower` and then `castle` (a row of towers two high) are each shown three times as the cells a
person would fill (`spg demos record`, no program anywhere), learned from primitives and then
from the library, and the learned castle is executed with physics at sizes never demonstrated;
the section reports whether every block landed in exactly the cell the shown concept implies.
"""

from __future__ import annotations

import time
from pathlib import Path
from typing import Callable

import numpy as np

from spg.demos.cells_file import Cell, Placements
from spg.demos.episode import layout_for, run_episode
from spg.demos.record import write_hand_demo
from spg.demos.schema import load_demonstration
from spg.lang import parse_call
from spg.library import Library, save_library
from spg.library.learner import LearnConfig, find_demo_files, learn_concept
from spg.pipeline.report import ExtraSection
from spg.world.config import WorldConfig

SHOWN = {
    "tower": ("blue dice", lambda n: [(0, 0, z) for z in range(n)]),
    "castle": ("red cubes", lambda n: [(x, 0, z) for x in range(n) for z in range(2)]),
}
DEMO_SIZES = (2, 3, 4)
TEST_SIZES = (6, 8)


def _cells_of(concept: str, n: int) -> list[Cell]:
    """The cells a person fills to show `concept` at size n."""
    return list(SHOWN[concept][1](n))


def hand_demos_section(run_dir: Path, log: Callable[[str], None]) -> ExtraSection | None:
    """Record, learn and execute; a section with the programs, a table and a picture of the largest castle.

    run_dir: the run folder (the demonstrations go to run_dir/hand_demos, the library beside them).
    log: progress messages.
    """
    t0 = time.perf_counter()
    log("taught by showing: recording tower and castle from cells, learning, executing larger castles")
    root = run_dir / "hand_demos"
    library = Library()
    programs = []
    for concept, (what, _) in SHOWN.items():
        for n in DEMO_SIZES:
            write_hand_demo(
                f"build a {concept} of size {n} using {what}",
                Placements(tuple(_cells_of(concept, n))),
                root / concept / f"{concept}_{n}",
                seed=n,
                render=False,
            )
        files = find_demo_files([root / concept])
        outcome = learn_concept(
            [load_demonstration(f) for f in files], library, LearnConfig(), [str(f) for f in files]
        )
        library = library.with_entry(outcome.entry)
        programs.append(outcome.entry.concept.source)
    save_library(library, root / "library.json")
    concepts, config = library.concepts(), WorldConfig()
    rows, picture = [], root / f"castle_{TEST_SIZES[-1]}.png"
    for n in TEST_SIZES:
        call = f"castle({n}, filter('green', 'lego'))"
        layout = layout_for(concepts, parse_call(call, concepts), np.random.default_rng(n), config)
        result = run_episode(
            concepts, call, layout, config, seed=n, png=picture if n == TEST_SIZES[-1] else None
        )
        got = sorted(
            tuple(int(v) for v in np.round(np.subtract(p.final, layout.start) / config.edge))
            for p in result.trace.placements
        )
        rows.append(
            {
                "call": call,
                "blocks": len(result.trace.placements),
                "exact cells": got == sorted(_cells_of("castle", n)),
                "all standing": result.all_supported and not result.error,
            }
        )
    seconds = time.perf_counter() - t0
    lines = [
        f"{r['call']}: {r['blocks']} blocks, exact cells {r['exact cells']}, all standing {r['all standing']}"
        for r in rows
    ]
    text = (
        f"Demonstrated by cells only (spg demos record, sizes {', '.join(map(str, DEMO_SIZES))}; no program "
        f"written), learned (analytic planner), then executed with physics at unseen sizes ({seconds:.1f} s):\n\n"
        + "\n\n".join(programs)
        + "\n\n"
        + "\n".join(lines)
    )
    return ExtraSection(
        "Taught by showing (spg demos record)",
        text,
        images=((f"castle({TEST_SIZES[-1]}) executed from the learned program", picture),),
        data={"programs": programs, "executions": rows, "seconds": seconds},
        preformatted=True,
    )
