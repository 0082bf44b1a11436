"""`spg demos record` end to end: a user concept shown three times by cells, learned, executed at unseen sizes."""

from __future__ import annotations

import json
import re
import subprocess
from pathlib import Path

import numpy as np
import pytest

from spg.cli.record_cmd import parse_at
from spg.core.errors import BadInputError
from spg.demos.cells_file import parse_cells
from spg.demos.episode import layout_for, run_episode
from spg.demos.record import write_hand_demo
from spg.demos.schema import load_demonstration
from spg.lang import parse_call
from spg.library import Library
from spg.library.learner import LearnConfig, find_demo_files, learn_concept
from spg.world.config import WorldConfig
from tests.cli.conftest import run_in_process


def spg(*args: object) -> subprocess.CompletedProcess[str]:
    """Run the real `spg` entry point, as a user would (in this process: tests/cli/conftest.py)."""
    return run_in_process(*args)


def learn(folder: Path, library: Library) -> Library:
    """The library with the concept of the demonstrations below `folder` learned (analytic planner)."""
    files = find_demo_files([folder])
    outcome = learn_concept(
        [load_demonstration(f) for f in files], library, LearnConfig(), [str(f) for f in files]
    )
    return library.with_entry(outcome.entry)


def castle_cells(n: int) -> list[list[int]]:
    """What a person places for a castle of size n: n columns two blocks high, left to right."""
    return [[x, 0, z] for x in range(n) for z in range(2)]


def test_a_concept_shown_by_cells_is_learned_and_executes_exactly_at_unseen_sizes(tmp_path: Path) -> None:
    # the library knows `tower`, itself learned from hand-made demonstrations
    for n in (2, 3, 4):
        write_hand_demo(
            f"build a tower of size {n} using blue dice",
            parse_cells([[0, 0, z] for z in range(n)]),
            tmp_path / "tower" / f"t{n}",
            seed=n,
            render=False,
        )
    library = learn(tmp_path / "tower", Library())
    # the new concept: three demonstrations by `spg demos record`, cells only
    for n in (2, 3, 4):
        cells = tmp_path / f"castle_{n}.json"
        cells.write_text(json.dumps(castle_cells(n)))
        r = spg(
            "demos", "record", "--instruction", f"build a castle of size {n} using red cubes",
            "--cells", cells, "--seed", n, "--no-images", "--out", tmp_path / "castle" / f"c{n}",
        )  # fmt: skip
        assert r.returncode == 0, r.stderr
        assert f"recorded {2 * n} placements" in r.stdout
    library = learn(tmp_path / "castle", library)
    concepts = library.concepts()
    assert "castle" in concepts and "for " in concepts["castle"].source
    config = WorldConfig()
    for n in (6, 7):
        call = f"castle({n}, filter('green', 'lego'))"
        layout = layout_for(concepts, parse_call(call, concepts), np.random.default_rng(n), config)
        result = run_episode(concepts, call, layout, config, seed=n)
        assert result.error == "" and result.all_supported
        got = sorted(
            tuple(int(v) for v in np.round((np.subtract(p.final, layout.start)) / config.edge))
            for p in result.trace.placements
        )
        assert got == sorted(tuple(c) for c in castle_cells(n))


@pytest.mark.parametrize(
    ("cells", "extra", "message"),
    [
        ([[0, 0, 0], [0, 0, 2]], (), r"step 2 \(cell \[0, 0, 2\]\): would float"),
        ([[0, 0.5, 0]], (), r"cells.0.1 \(step 1\): expected an integer"),
        (
            [[0, 0, 0]],
            ("--observations", "images", "--no-images"),
            r"images-only demonstrations need rendered",
        ),
    ],
)
def test_refusals_are_one_error_line_and_nothing_is_written(
    tmp_path: Path, cells: object, extra: tuple[str, ...], message: str
) -> None:
    f = tmp_path / "CELLS.json"
    f.write_text(json.dumps(cells))
    out = tmp_path / "demo"
    r = spg("demos", "record", "--instruction", "build a tower of size 2", "--cells", f, "--out", out, *extra)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:"), r.stderr
    assert re.search(message, r.stderr), r.stderr
    assert not out.exists() and sorted(p.name for p in tmp_path.iterdir()) == ["CELLS.json"]


def test_at_is_two_numbers() -> None:
    assert parse_at("0.1,-0.05") == (0.1, -0.05) and parse_at(None) is None
    with pytest.raises(BadInputError, match=r"--at: cannot read 'x'"):
        parse_at("x")


def test_blocks_come_from_a_scene_file(tmp_path: Path) -> None:
    e = WorldConfig().edge
    scene = {
        "objects": [
            {"id": 7, "color": "red", "shape": "cube", "position": [0.3, 0.2, e / 2]},
            {"id": 8, "color": "red", "shape": "cube", "position": [-0.3, 0.2, e / 2]},
            {"id": 9, "color": "blue", "shape": "cube", "position": [0.0, 0.3, e / 2]},
        ]
    }
    (tmp_path / "scene.json").write_text(json.dumps(scene))
    (tmp_path / "cells.json").write_text(json.dumps({"cells": [[0, 0, 0], [0, 0, 1]], "blocks": [8, 7]}))
    r = spg(
        "demos", "record", "--instruction", "build a tower of size 2 using red cubes", "--cells", tmp_path / "cells.json",
        "--scene", tmp_path / "scene.json", "--at", "0.1,-0.1", "--no-images", "--out", tmp_path / "d",
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    demo = load_demonstration(tmp_path / "d" / "demo.json")
    assert [o.id for o in demo.keyframes[0].objects] == [7, 8, 9]
    last = {o.id: o.pose.position for o in demo.keyframes[-1].objects}
    assert np.allclose(last[8], (0.1, -0.1, e / 2), atol=0.005) and np.allclose(
        last[7], (0.1, -0.1, 1.5 * e), atol=0.005
    )
    assert np.allclose(last[9], (0.0, 0.3, e / 2), atol=0.005)
