"""A Dataset-I/II-shaped folder of exact (lattice) demonstrations, written like the real ones."""

import numpy as np

from spg.concepts import CURRICULUM, paper_concepts, reversed_name
from spg.demos.schema import save_demonstration
from spg.demos.synthetic import lattice_demo
from spg.ground.demonstration import TaskSpec
from spg.world.config import COLORS, SHAPES


def write_lattice_dataset(root, dataset, concepts=CURRICULUM, sizes=(3, 4, 5), seed=0):
    gt = paper_concepts()
    for ci, name in enumerate(concepts):
        shown = reversed_name(name) if dataset == "II" else name
        for n in sizes:
            rng = np.random.default_rng([seed, ci, n])
            task = TaskSpec(
                shown, (n,), COLORS[int(rng.integers(len(COLORS)))], SHAPES[int(rng.integers(len(SHAPES)))]
            )
            demo = lattice_demo(gt, task, rng, program=name)
            save_demonstration(demo, root / dataset / shown / f"{shown}_{n}_0" / "demo.json")
    return root
