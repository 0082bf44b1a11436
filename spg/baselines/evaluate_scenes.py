"""Predicted targets -> scenes: the query of a scene, world targets, placement, same-kind matching.

Blocks of one colour and shape are interchangeable, so before scoring the moved blocks are
matched to the gold structure's blocks of the same kind (nearest first, `relabel`): the baseline
is not penalised for picking another red cube than the gold program.
"""

from __future__ import annotations

from collections import defaultdict
from typing import TYPE_CHECKING, Sequence

import numpy as np

from spg.baselines.features import scene_example
from spg.baselines.predict import Prediction, Query
from spg.baselines.registry import Variant
from spg.core.types import Scene
from spg.demos.episode import Layout
from spg.demos.synthetic import observe
from spg.eval.metrics import moved_ids
from spg.world.config import WorldConfig
from spg.world.geometry import Camera

if TYPE_CHECKING:
    from spg.world.tabletop import TabletopEnv


def relabel(initial: Scene, final: Scene, gold: Scene, edge: float) -> Scene:
    """`final` with same-kind blocks renamed so the moved ones line up with the gold's moved ones."""
    tol = edge / 4
    mine, theirs = moved_ids(initial, final, tol), moved_ids(initial, gold, tol)
    at = {o.id: np.asarray(o.pose.position) for o in final.objects}
    gold_at = {o.id: np.asarray(o.pose.position) for o in gold.objects}
    kinds: dict[tuple[str, str], list[int]] = defaultdict(list)
    for o in final.objects:
        kinds[(o.color, o.shape)].append(o.id)
    perm: dict[int, int] = {}
    for ids in kinds.values():
        src = sorted(i for i in ids if i in mine)
        dst = sorted(i for i in ids if i in theirs)
        pairs = sorted((float(np.linalg.norm(at[s] - gold_at[d])), s, d) for s in src for d in dst)
        m: dict[int, int] = {}
        for _, s, d in pairs:
            if s not in m and d not in m.values():
                m[s] = d
        rest_src = [i for i in ids if i not in m]
        rest_dst = [i for i in ids if i not in m.values()]
        keep = set(rest_src) & set(rest_dst)
        m.update({i: i for i in keep})
        m.update(zip([i for i in rest_src if i not in keep], [i for i in rest_dst if i not in keep]))
        perm.update(m)
    by_id = {o.id: o for o in final.objects}
    renamed = [
        type(o)(perm[o.id], by_id[perm[o.id]].color, by_id[perm[o.id]].shape, o.box, o.pose)
        for o in final.objects
    ]
    return Scene(tuple(sorted(renamed, key=lambda o: o.id)))


def table_z(start_z: float, world: WorldConfig) -> float:
    """z (edges, relative to the head's start) of a block resting on the table."""
    return (world.edge / 2 - start_z) / world.edge


def query_of(
    v: Variant,
    instruction: str,
    initial: Scene,
    layout: Layout,
    gold_moved: set[int],
    world: WorldConfig,
    seed: int,
) -> Query:
    """The variant's prediction query for one scene."""
    ex = scene_example(instruction, initial, layout.start, world.edge)
    grounded = frozenset(gold_moved) if v.grounder else None
    return Query(ex, table_z(layout.start[2], world), grounded, v.samples, seed)


def world_targets(
    p: Prediction, initial: Scene, start: tuple[float, float, float], edge: float
) -> list[tuple[int, tuple[float, float, float]]]:
    """(id, world target) of the moved blocks, lowest first."""
    index = {o.id: k for k, o in enumerate(initial.objects)}
    out = []
    for i in p.moved_ids:
        rel = p.targets[index[i]]
        out.append((i, (start[0] + rel[0] * edge, start[1] + rel[1] * edge, start[2] + rel[2] * edge)))
    return sorted(out, key=lambda x: (x[1][2], x[0]))


def lattice_final(
    layout: Layout, placements: Sequence[tuple[int, tuple[float, float, float]]], world: WorldConfig
) -> Scene:
    """The scene with blocks put exactly at their targets (no physics: nothing falls)."""
    positions = {b.id: b.position for b in layout.blocks}
    yaws = {b.id: b.yaw for b in layout.blocks}
    for i, target in placements:
        positions[i] = target
        yaws[i] = 0.0
    return observe(layout.blocks, positions, yaws, Camera(world.camera), world.edge)


def physics_final(
    env: TabletopEnv, layout: Layout, seed: int, placements: Sequence[tuple[int, tuple[float, float, float]]]
) -> Scene:
    """Place the blocks one by one (lowest first) in PyBullet and observe the settled scene."""
    env.reset(seed=seed, blocks=layout.blocks)
    for i, target in placements:
        env.place(i, target)
    return env.observe()
