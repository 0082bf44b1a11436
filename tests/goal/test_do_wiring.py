"""`spg do` plans with spg.goal when the scene holds blocks that matter: reuse, repair, clear."""

import json
import math

from spg.agent.agent import Surroundings, do_instruction
from spg.concepts import paper_concepts_source
from spg.demos.scene_file import scene_to_json
from spg.goal.scenarios import faulty_tower, row_to_staircase
from spg.library import Library, save_library
from spg.library.store import add_program
from spg.world.config import WorldConfig
from tests.cli.conftest import run_in_process
from tests.goal.conftest import E


def test_do_repairs_the_faulty_tower_at_its_cell(concepts):
    sc = faulty_tower()
    out = do_instruction(
        "build a tower of size 3 using red cubes",
        concepts,
        Surroundings(sc.blocks, WorldConfig()),
        at=(0.0, 0.0),
    )
    assert out.ok, out.error
    assert "take the green cube 1 off the tower" in out.execution.words
    ids = [s.object_id for s in out.grounding.goal.slots]
    assert ids[0] == 0 and 1 not in ids
    final = {o.id: o.pose.position for o in out.execution.final.objects}
    for k, oid in enumerate(ids):
        assert math.dist(final[oid], (0.0, 0.0, (k + 0.5) * E)) < 0.2 * E
    data = out.result(0)
    assert [m["object_id"] for m in data["moves"]] == [m.object_id for m in out.execution.moves]
    assert len(data["moves"]) == 4 and all(len(m["from"]) == 3 and len(m["to"]) == 3 for m in data["moves"])


def test_do_finishes_the_staircase_and_the_cli_prints_the_plan(tmp_path):
    sc = row_to_staircase()
    scene = tmp_path / "row.json"
    scene.write_text(json.dumps(scene_to_json(E, sc.blocks)))
    lib = tmp_path / "lib.json"
    save_library(add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), lib)
    out = tmp_path / "r.json"
    proc = run_in_process(
        "do",
        "build a staircase of size 3 using magenta dice",
        *["--library", str(lib), "--scene", str(scene), "--out", str(out)],
    )
    assert proc.returncode == 0, proc.stdout + proc.stderr
    assert "plan: put the magenta dice" in proc.stdout
    data = json.loads(out.read_text())
    assert len(data["moves"]) == 3 and all(c["satisfied"] for c in data["checks"])
    start = {o["id"]: o["position"] for o in data["initial_scene"]}
    final = {o["id"]: o["position"] for o in data["final_scene"]}
    assert all(math.dist(start[i], final[i]) < 0.003 for i in (0, 1, 2, 6, 7))  # the row stays, reused


def test_do_clears_taken_at_cells(concepts):
    from spg.core.types import BlockSpec
    from tests.goal.conftest import scattered

    at = (0.3, -0.2)
    blocker = BlockSpec(0, "yellow", "lego", (at[0] + E, at[1], E / 2), 0.3)
    blocks = (blocker, *scattered([("red", "cube")] * 3, seed=8, first_id=1, keep_out=[(at[0], at[1], 0.0)]))
    out = do_instruction(
        "build a row of size 3 using red cubes", concepts, Surroundings(blocks, WorldConfig()), at=at
    )
    assert out.ok, out.error
    assert out.execution.words[0] == "move the yellow lego 0 out of the way"
    assert out.grounding.goal.start[:2] == at and all(c.satisfied for c in out.checks)
