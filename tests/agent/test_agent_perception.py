"""`spg do --perception`: the agent's state is what its camera sees; checks stay on ground truth."""

from __future__ import annotations

import json
from typing import Sequence

import torch

from spg.agent.agent import Surroundings, do_instruction
from spg.concepts import paper_concepts_source
from spg.core.types import BlockSpec
from spg.demos.scene_file import scene_to_json
from spg.library import Library, save_library
from spg.library.store import add_program
from spg.perception.acting import nudge_last, sight_of
from spg.perception.grounding_net import Grounder
from spg.perception.grounding_train import save_grounder
from spg.world.config import WorldConfig


def row_of(kinds: Sequence[tuple[str, str]], world: WorldConfig = WorldConfig()) -> tuple[BlockSpec, ...]:
    """Loose blocks in two rows in front of the table's centre, in the camera's view."""
    e = world.edge
    return tuple(
        BlockSpec(i, c, s, (-0.15 + (i % 6) * 3 * e, -0.12 - (i // 6) * 3 * e, e / 2))
        for i, (c, s) in enumerate(kinds)
    )


class SwappedColours(torch.nn.Module):
    """A grounding network that reads red as blue and blue as red (its colour logits swapped)."""

    def __init__(self, inner: Grounder) -> None:
        super().__init__()
        self.inner = inner
        self.config = inner.config
        cs = list(inner.config.colors)
        order = list(range(len(cs)))
        r, b = cs.index("red"), cs.index("blue")
        order[r], order[b] = b, r
        self.order = order

    def forward(self, crops: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        cl, sl = self.inner(crops)
        return cl[:, self.order], sl


def test_the_agent_chooses_the_blocks_it_sees_not_the_ones_the_simulator_has(concepts, tiny_grounder) -> None:
    model, _ = tiny_grounder
    blocks = row_of([("red", "dice")] * 3 + [("blue", "dice")] * 3)
    out = do_instruction(
        "build a tower of size 3 using red dice",
        concepts,
        Surroundings(blocks, WorldConfig()),
        perceive=sight_of(SwappedColours(model)),  # type: ignore[arg-type]
    )
    data = out.result(0)
    # it built from the blocks it saw as red: the truly blue ones; the ground-truth check catches it
    seen = {p["id"]: p["color"] for p in data["perceived"]}
    assert [seen[a["object_id"]] for a in data["assignment"]] == ["red"] * 3
    built = [
        o["color"]
        for o in data["final_scene"]
        for a in data["assignment"]
        if sum((u - v) ** 2 for u, v in zip(o["position"], a["target"])) ** 0.5 < 0.01
    ]
    assert built == ["blue"] * 3
    assert not out.ok and "check failed" in out.error
    assert all(c["satisfied"] for c in data["checks_perceived"])  # on its image it did what it meant


def test_a_colour_constraint_grounded_by_the_tiny_network_holds_on_the_true_scene(
    concepts, tiny_grounder
) -> None:
    model, _ = tiny_grounder
    blocks = row_of([("red", "dice")] * 2 + [("blue", "dice")] * 2 + [("green", "dice")] * 2)
    out = do_instruction(
        "build a tower of size 4 using dice. no block should have the same color as the block on top of it",
        concepts,
        Surroundings(blocks, WorldConfig()),
        perceive=sight_of(model),
    )
    data = out.result(0)
    assert out.ok, out.error
    assert data["checks"] and all(c["satisfied"] for c in data["checks"])
    assert data["checks_perceived"] and all(c["satisfied"] for c in data["checks_perceived"])
    # the scenes are the simulator's ground truth; `perceived` beside them holds what was seen
    assert {o["id"]: o["color"] for o in data["initial_scene"]} == {b.id: b.color for b in blocks}
    seen = data["perceived"]
    assert len(seen) == 6
    assert set(seen[0]) == {"id", "position", "yaw", "color", "shape", "p_color", "p_shape"}
    # every move starts exactly at a perceived position and names the body found there
    where = {p["id"]: p["position"] for p in seen}
    assert len(data["moves"]) == 4
    for m in data["moves"]:
        assert m["from"] == where[m["object_id"]]
        assert isinstance(m["body"], int)
    # the perceived position is the depth's, not the simulator's (close to it, not equal)
    truth = [o["position"] for o in data["initial_scene"]]
    assert all(
        min(sum((a - b) ** 2 for a, b in zip(p, t)) ** 0.5 for t in truth) < 0.005 for p in where.values()
    )
    assert not all(p in truth for p in where.values())


def test_a_block_knocked_off_the_tower_is_noticed_and_put_back(concepts, tiny_grounder) -> None:
    model, _ = tiny_grounder
    blocks = row_of([("red", "dice")] * 3 + [("green", "dice")] * 3)
    out = do_instruction(
        "build a tower of size 3 using red dice",
        concepts,
        Surroundings(blocks, WorldConfig()),
        perceive=sight_of(model, disturb=nudge_last(2)),
    )
    data = out.result(0)
    assert out.ok, out.error
    assert data["repairs"] and data["repairs"][0]["fixed"] and data["repairs"][0]["after_placement"] == 2
    repair = [m for m in data["moves"] if m["repair"]]
    assert len(repair) == 1 and len(data["moves"]) == 4


def test_without_repairs_the_knocked_block_fails_the_checks(concepts, tiny_grounder) -> None:
    model, _ = tiny_grounder
    blocks = row_of([("red", "dice")] * 3 + [("green", "dice")] * 3)

    def no_repairs(env):  # type: ignore[no-untyped-def]
        world = sight_of(model, disturb=nudge_last(2))(env)
        world.repairs = 0
        return world

    out = do_instruction(
        "build a tower of size 3 using red dice",
        concepts,
        Surroundings(blocks, WorldConfig()),
        perceive=no_repairs,
    )
    assert not out.ok and "not seen at its target" in out.error


def test_spg_do_perception_writes_the_contract_fields(tmp_path, tiny_grounder, spg) -> None:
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
    assert all(c["satisfied"] for c in data["checks_perceived"])
    assert len(data["perceived"]) == 6
    colour = {p["id"]: p["color"] for p in data["perceived"]}
    assert sorted(colour[a["object_id"]] for a in data["assignment"]) == ["green", "green", "red"]


def tower_and_loose(world: WorldConfig = WorldConfig()) -> tuple[BlockSpec, ...]:
    """A tower of two red dice beside loose red, blue (three) and green dice."""
    e = world.edge
    built = tuple(BlockSpec(i, "red", "dice", (0.05, 0.0, e / 2 + i * e)) for i in range(2))
    loose = row_of([("red", "dice"), ("blue", "dice")] * 2 + [("blue", "dice"), ("green", "dice")])
    return built + tuple(BlockSpec(b.id + 2, b.color, b.shape, b.position) for b in loose)


def test_goal_planning_reuses_the_tower_it_sees(concepts, tiny_grounder) -> None:
    model, _ = tiny_grounder
    out = do_instruction(
        "build a tower of size 3 using red dice",
        concepts,
        Surroundings(tower_and_loose(), WorldConfig()),
        perceive=sight_of(model),
    )
    data = out.result(0)
    assert out.ok, out.error
    assert len(data["moves"]) == 1  # the two it saw standing are kept: one red die on top
    assert all(c["satisfied"] for c in data["checks_perceived"])


def test_goal_planning_plans_over_what_it_sees_even_when_misread(concepts, tiny_grounder) -> None:
    model, _ = tiny_grounder
    out = do_instruction(
        "build a tower of size 3 using red dice",
        concepts,
        Surroundings(tower_and_loose(), WorldConfig()),
        perceive=sight_of(SwappedColours(model)),  # type: ignore[arg-type]
    )
    data = out.result(0)
    # the tower it sees is blue and the loose blue dice look red to it: no simulator colour swaps
    # the right blocks in behind its back; the ground-truth checks fail, its own image agrees
    assert not out.ok and "check failed" in out.error
    assert all(c["satisfied"] for c in data["checks_perceived"])
