"""`--replay FILE.rrd`: the build as a rerun recording, read back with rerun's own reader."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

from spg.concepts import paper_concepts, paper_concepts_source
from spg.core.errors import BadInputError
from spg.demos.episode import layout_for, run_episode
from spg.lang import parse_call
from spg.library import Library, save_library
from spg.library.store import add_program
from spg.replay.recorder import ReplayRecorder, check_replay_path
from spg.robot.registry import make_robot
from spg.world.bullet import import_pybullet
from spg.world.tabletop import TabletopEnv
from tests.replay.conftest import need


def _read(path) -> dict[str, list[dict[str, object]]]:
    """entity path -> its rows (sim_time in ns, the component columns), read with rerun's RrdReader."""
    rr, pa = need("rerun"), need("pyarrow")
    rows: dict[str, list[dict[str, object]]] = {}
    for chunk in rr.chunk.RrdReader(path).stream().to_chunks():
        batch = chunk.to_record_batch()
        names = [n for n in batch.schema.names if n not in ("log_time", "rerun.controls.RowId")]
        cols = {
            n: (batch.column(n).cast(pa.int64()) if n == "sim_time" else batch.column(n)).to_pylist()
            for n in names
        }
        for i in range(chunk.num_rows):
            rows.setdefault(chunk.entity_path, []).append({n: cols[n][i] for n in names})
    return rows


def _last_translation(rows: list[dict[str, object]]) -> list[float]:
    moves = [r for r in rows if r.get("Transform3D:translation")]
    last = max(moves, key=lambda r: r["sim_time"])  # type: ignore[arg-type,return-value]
    return list(last["Transform3D:translation"][0])  # type: ignore[index]


def test_execute_writes_a_replay_whose_blocks_end_where_the_result_says(tmp_path, spg) -> None:
    need("rerun")
    prog, out, rrd = tmp_path / "paper.py", tmp_path / "r.json", tmp_path / "build.rrd"
    prog.write_text(paper_concepts_source())
    call = "tower(2, filter('blue', 'lego'))"
    spg(
        "execute", "--program", prog, "--call", call, "--seed", "3", "--out", out, "--replay", rrd, check=True
    )
    data = json.loads(out.read_text())
    rows = _read(rrd)
    ids = [o["id"] for o in data["initial_scene"]]
    for oid in ids:  # every block: a box of the block's edge, then its poses over simulated time
        box = next(r for r in rows[f"/world/blocks/{oid}"] if r.get("Boxes3D:half_sizes"))
        assert box["Boxes3D:half_sizes"] == [pytest.approx([0.025] * 3)]
    for p in data["placements"]:
        moved = rows[f"/world/blocks/{p['object_id']}"]
        times = [r["sim_time"] for r in moved if r.get("Transform3D:translation")]
        assert len(times) >= 2 and times == sorted(times)
        first = next(r for r in moved if r.get("Transform3D:translation"))["Transform3D:translation"][0]
        start = next(o["position"] for o in data["initial_scene"] if o["id"] == p["object_id"])
        assert math.dist(first, start) < 1e-3  # where it lay at first
        assert math.dist(_last_translation(moved), p["final"]) < 1e-3  # where it ended, on its target
    assert any(
        r.get("Boxes3D:half_sizes") for e, rs in rows.items() if e.startswith("/world/bodies") for r in rs
    )
    assert not list(tmp_path.glob(".build.rrd.*"))  # no temporary file left


def test_the_arm_is_in_the_replay_with_its_links_moving(tmp_path) -> None:
    need("rerun")
    concepts = paper_concepts()
    rrd = tmp_path / "arm.rrd"
    recorder = ReplayRecorder(rrd)
    bot = make_robot("panda", on_step=recorder)
    call = "tower(1, filter('red', 'cube'))"
    layout = layout_for(concepts, parse_call(call, concepts), np.random.default_rng(2), region=bot.region)
    pb = import_pybullet()
    with TabletopEnv(placer=bot.placer) as env:
        result = run_episode(concepts, call, layout, env=env, seed=2)
        bodies = [
            pb.getBodyUniqueId(i, physicsClientId=env.client)
            for i in range(pb.getNumBodies(physicsClientId=env.client))
        ]
        arm = [b for b in bodies if pb.getNumJoints(b, physicsClientId=env.client)]
    assert result.error == ""
    recorder.close()
    rows = _read(rrd)
    (body,) = arm
    hand = rows[f"/world/bodies/{body}/link8"]  # the Panda's hand
    assert len([r for r in hand if r.get("Transform3D:translation")]) > 100
    assert any(r.get("Asset3D:blob") for r in rows[f"/world/bodies/{body}/link8/visual8"])
    xy = [r["Transform3D:translation"][0][:2] for r in hand if r.get("Transform3D:translation")]
    (placed,) = result.trace.placements
    pick = next(b.position for b in layout.blocks if b.id == placed.object_id)
    assert min(math.dist(p, pick[:2]) for p in xy) < 0.01  # the hand went over the block it picked
    assert min(math.dist(p, placed.target[:2]) for p in xy) < 0.01  # and over its target


def test_without_rerun_the_flag_says_how_to_install_it(monkeypatch, tmp_path) -> None:
    monkeypatch.setitem(sys.modules, "rerun", None)  # as if the optional extra were not installed
    with pytest.raises(
        BadInputError, match=r"--replay needs the rerun SDK.*pip install 'spg\[replay\]'"
    ) as err:
        check_replay_path(tmp_path / "x.rrd")
    assert err.value.exit_code == 2


def test_a_replay_file_must_end_in_rrd(tmp_path) -> None:
    with pytest.raises(BadInputError, match=r"--replay .*x\.gif: the file must end in \.rrd"):
        check_replay_path(tmp_path / "x.gif")


def test_do_writes_a_replay_where_every_moved_block_ends_on_its_placement(tmp_path, spg) -> None:
    need("rerun")
    lib, out, rrd = tmp_path / "lib.json", tmp_path / "r.json", tmp_path / "do.rrd"
    save_library(add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), lib)
    text = "build a tower of size 2 using red blocks"
    spg("do", text, "--library", lib, "--seed", "4", "--out", out, "--replay", rrd, check=True)
    data = json.loads(out.read_text())
    assert data["error"] == "" and len(data["placements"]) == 2
    rows = _read(rrd)
    for p in data["placements"]:
        assert math.dist(_last_translation(rows[f"/world/blocks/{p['object_id']}"]), p["final"]) < 1e-3
