"""More learning demonstrations for the data-scaling curve (`spg baseline train --train-demos N`).

N demonstrations of the paper's concepts, run from the gold programs at the sizes of Dataset I
(3, 4, 5), cycling through concept x size, each with its own random colour, shape, scene and
phrasing. They are run on the lattice (spg.demos.synthetic.lattice_demo: blocks put exactly at
the program's cells), so thousands take seconds; the physics demonstrations of
`spg demos datasets` end in the same cells up to settling (under 0.01 edge). The seeds are
learning seeds (below spg.eval.tasks' evaluation range): no test scene is among them.
"""

from __future__ import annotations

from spg.concepts import CURRICULUM, paper_concepts, reversed_name
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.sketch.phrasing import instruction_for
from spg.world.config import COLORS, SHAPES, WorldConfig

SIZES: tuple[int, ...] = (3, 4, 5)  # Dataset I's
STREAM = 0x7E4D  # tags the generated demonstrations' rng seed sequences


def generated_demos(
    n: int, seed: int = 0, dataset: str = "I", world: WorldConfig = WorldConfig(), n_distractors: int = 6
) -> list[Demonstration]:
    """n demonstrations from the gold programs (concept x size in turn; Dataset II: reversed names)."""
    import numpy as np

    gold = paper_concepts()
    out = []
    for i in range(n):
        concept = CURRICULUM[i % len(CURRICULUM)]
        size = SIZES[(i // len(CURRICULUM)) % len(SIZES)]
        rng = np.random.default_rng([STREAM, seed, i])
        colour, shape = COLORS[int(rng.integers(len(COLORS)))], SHAPES[int(rng.integers(len(SHAPES)))]
        name = reversed_name(concept) if dataset.upper() == "II" else concept
        text = instruction_for(TaskSpec(name, (size,), colour, shape), rng)
        task = TaskSpec(concept, (size,), colour, shape)
        out.append(lattice_demo(gold, task, rng, world, n_distractors, instruction=text))
    return out
