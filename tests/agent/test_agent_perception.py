"""`spg do --perception`: the agent reasons over what the grounding module sees, checks on ground truth."""

from __future__ import annotations

import dataclasses
import json
from typing import Sequence

from spg.agent.agent import Surroundings, do_instruction
from spg.concepts import paper_concepts_source
from spg.core.types import BlockSpec
from spg.demos.scene_file import scene_to_json
from spg.library import Library, save_library
from spg.library.store import add_program
from spg.perception.grounding_train import save_grounder
from spg.perception.scene_blocks import PerceivedScene, scene_perceiver
from spg.world.config import WorldConfig


def row_of(kinds: Sequence[tuple[str, str]], world: WorldConfig = WorldConfig()) -> tuple[BlockSpec, ...]:
    """Loose blocks in two rows in front of the table's centre, in the camera's view."""
    e = world.edge
    return tuple(
        BlockSpec(i, c, s, (-0.15 + (i % 6) * 3 * e, -0.12 - (i // 6) * 3 * e, e / 2))
        for i, (c, s) in enumerate(kinds)
    )


def test_the_agent_assigns_blocks_by_what_it_perceives(concepts) -> None:
    blocks = row_of([("red", "dice")] * 3 + [("blue", "dice")] * 3)
    swap = {"red": "blue", "blue": "red"}

    def colour_blind(seen: Sequence[BlockSpec], world: WorldConfig) -> PerceivedScene:
        """A perception that reads red as blue and blue as red."""
        return PerceivedScene(tuple(dataclasses.replace(b, color=swap[b.color]) for b in seen), (), ())

    out = do_instruction(
        "build a tower of size 3 using red dice",
        concepts,
        Surroundings(blocks, WorldConfig()),
        perceive=colour_blind,
    )
    # it took the blocks it saw as red: the truly blue ones; the ground-truth check catches it
    assert sorted(s.object_id for s in out.grounding.goal.slots) == [3, 4, 5]
    data = out.result(0)
    assert {o["color"] for o in data["final_scene"] if o["id"] in (3, 4, 5)} == {"blue"}
    assert "perceived" in data


def test_colour_constraint_grounded_by_the_tiny_network_holds_on_the_true_scene(
    concepts, tiny_grounder
) -> None:
    model, _ = tiny_grounder
    blocks = row_of([("red", "dice")] * 2 + [("blue", "dice")] * 2 + [("green", "dice")] * 2)
    out = do_instruction(
        "build a tower of size 4 using dice. no block should have the same color as the block on top of it",
        concepts,
        Surroundings(blocks, WorldConfig()),
        perceive=scene_perceiver(model),
    )
    data = out.result(0)
    assert out.ok, out.error
    assert data["checks"] and all(c["satisfied"] for c in data["checks"])
    # the scenes are the simulator's ground truth; `perceived` beside them holds what was seen
    assert {o["id"]: o["color"] for o in data["initial_scene"]} == {b.id: b.color for b in blocks}
    seen = data["perceived"]["initial_scene"]
    assert data["perceived"]["unseen"] == [] and {o["object_id"] for o in seen} == {b.id for b in blocks}
    truth = {b.id: b.color for b in blocks}
    assert all(o["color"] == truth[o["object_id"]] for o in seen)


def test_spg_do_perception_writes_perceived_beside_the_ground_truth(tmp_path, tiny_grounder, spg) -> None:
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)
    lib = tmp_path / "lib.json"
    save_library(add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), lib)
    blocks = row_of([("red", "dice")] * 3 + [("green", "dice")] * 3)
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(scene_to_json(WorldConfig().edge, blocks)))
    out = tmp_path / "RESULT.json"
    text = "build a tower of size 3 using dice. exactly 2 blocks are green"
    args = ("--library", lib, "--scene", scene, "--out", out, "--neural-dir", tmp_path / "neural")
    spg("do", text, *args, "--perception", check=True)
    data = json.loads(out.read_text())
    assert data["error"] == "" and all(c["satisfied"] for c in data["checks"])
    assert len(data["perceived"]["initial_scene"]) == 6
    final = {o["id"]: o["color"] for o in data["final_scene"]}
    assert sorted(final[a["object_id"]] for a in data["assignment"]) == ["green", "green", "red"]
