"""No oracle under `--perception`: every read of the simulator's truth outside `ground_truth` raises.

The simulator's pose, id and attribute queries (TabletopEnv's pose/position/observe/specs/ids,
PyBullet's pose and collision queries) are replaced by ones that raise unless a `ground_truth`
block is open: the world's lay-out, the gripper's physics query and carry, the final record for
the ground-truth checks, the gold reference of `spg eval`. `spg do --perception` and
`spg eval --perception` then run through; the symbolic path, which reads the simulator's
attributes to decide, does not.
"""

from __future__ import annotations

import json
from typing import Any, Callable

import numpy as np
import pybullet
import pytest

from spg.concepts import paper_concepts, paper_concepts_source
from spg.demos.episode import layout_for, run_episode
from spg.demos.scene_file import scene_to_json
from spg.lang import parse_call
from spg.library import Library, save_library
from spg.library.store import add_program
from spg.perception.grounding_train import save_grounder
from spg.world.config import WorldConfig
from spg.world.tabletop import TabletopEnv
from spg.world.truth import truth_reasons
from tests.agent.test_agent_perception import row_of

TRUTH_METHODS = ("pose", "position", "observe", "body_of", "object_of", "block_body_at", "shape_swapped")
PYBULLET_QUERIES = (
    "getBasePositionAndOrientation",
    "getAABB",
    "getOverlappingObjects",
    "getClosestPoints",
    "getContactPoints",
    "rayTest",
    "rayTestBatch",
    "getVisualShapeData",
)


class Oracle(BaseException):
    """The simulator's truth was read where a decision is made."""


def guarded(name: str, fn: Callable[..., Any], log: list[str]) -> Callable[..., Any]:
    def wrapped(*args: Any, **kwargs: Any) -> Any:
        why = truth_reasons()
        if not why:
            raise Oracle(f"{name} read outside ground_truth")
        log.append(why[-1])
        return fn(*args, **kwargs)

    return wrapped


@pytest.fixture
def no_oracle(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Guards on; the list of the `ground_truth` reasons under which truth was read."""
    log: list[str] = []
    for name in TRUTH_METHODS:
        monkeypatch.setattr(
            TabletopEnv, name, guarded(f"TabletopEnv.{name}", getattr(TabletopEnv, name), log)
        )
    placed = TabletopEnv.placed
    assert isinstance(placed, property) and placed.fget is not None
    monkeypatch.setattr(TabletopEnv, "placed", property(guarded("TabletopEnv.placed", placed.fget, log)))

    def get_specs(env: TabletopEnv) -> Any:
        return guarded("TabletopEnv.specs", lambda: env.__dict__["_guarded_specs"], log)()

    def set_specs(env: TabletopEnv, value: Any) -> None:
        env.__dict__["_guarded_specs"] = value

    monkeypatch.setattr(TabletopEnv, "specs", property(get_specs, set_specs), raising=False)
    for name in PYBULLET_QUERIES:
        monkeypatch.setattr(pybullet, name, guarded(f"pybullet.{name}", getattr(pybullet, name), log))
    return log


def test_the_guard_catches_the_symbolic_path(no_oracle: list[str]) -> None:
    """Shown a path that decides from the simulator's attributes, the guard raises."""
    concepts = paper_concepts()
    call = "tower(3, filter('red', 'dice'))"
    layout = layout_for(concepts, parse_call(call, concepts), np.random.default_rng(0))
    with pytest.raises(Oracle, match="placed|specs"):
        run_episode(concepts, call, layout)


def test_spg_do_perception_runs_with_every_truth_query_guarded(
    tmp_path, tiny_grounder, spg, no_oracle
) -> None:
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)
    lib = tmp_path / "lib.json"
    save_library(add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), lib)
    blocks = row_of([("red", "dice")] * 3 + [("green", "dice")] * 3)
    scene = tmp_path / "scene.json"
    scene.write_text(json.dumps(scene_to_json(WorldConfig().edge, blocks)))
    out = tmp_path / "RESULT.json"
    args = ("--library", lib, "--scene", scene, "--out", out, "--neural-dir", tmp_path / "neural")
    spg(
        "do",
        "build a tower of size 3 using red dice",
        *args,
        "--perception",
        "--nudge-after",
        "2",
        check=True,
    )
    data = json.loads(out.read_text())
    assert data["error"] == "" and data["repairs"] and data["repairs"][0]["fixed"]
    reasons = set(no_oracle)
    assert any(r.startswith("gripper") for r in reasons) and any(
        r.startswith("the final scene") for r in reasons
    )


def test_spg_eval_perception_runs_with_every_truth_query_guarded(
    tmp_path, tiny_grounder, spg, no_oracle
) -> None:
    model, report = tiny_grounder
    save_grounder(model, tmp_path / "neural", report)
    lib = tmp_path / "lib.json"
    save_library(add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), lib)
    args = ("--library", lib, "--datasets", "I", "--concepts", "tower,row", "--sizes", "3", "--per-size", "1")
    proc = spg("eval", *args, "--perception", "--neural-dir", tmp_path / "neural", "--workers", "1", "--json")
    assert proc.returncode == 0, proc.stdout + proc.stderr
    tasks = json.loads(proc.stdout)["report"]["tasks"]
    assert len(tasks) == 2 and all(t["execution"] == "physics" and not t["gold_error"] for t in tasks)
    # the tiny network knows three colours and only dice: the learned programs ran on what it saw
    # (an unknown word selects nothing there); the gold reference read the simulator, guarded
    assert any(r.startswith("the reference") for r in no_oracle)
