"""`spg.demos.record`: hand-made demonstrations from cells; every refusal names the step and the reason."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from spg.core.types import BlockSpec, ObjectState
from spg.demos.cells_file import CellsFileError, Placements, load_cells_file, parse_cells
from spg.demos.hand_scene import HandScene
from spg.demos.record import HandPlan, RecordError, read_instruction, record_plan, write_hand_demo
from spg.demos.schema import load_demonstration
from spg.ground.demonstration import Demonstration
from spg.world.config import WorldConfig

E = WorldConfig().edge
Z0 = WorldConfig().block_z


def _scene(*blocks: tuple[int, str, str, float, float, int]) -> list[BlockSpec]:
    """Blocks (id, colour, shape, x, y, level) lying on the table (level 0) or stacked."""
    return [BlockSpec(i, c, s, (x, y, Z0 + lvl * E), 0.0) for i, c, s, x, y, lvl in blocks]


SCENE = _scene(
    (0, "red", "cube", -0.3, 0.3, 0),
    (1, "red", "cube", -0.2, 0.3, 0),
    (2, "blue", "cube", -0.1, 0.3, 0),
    (3, "red", "lego", 0.0, 0.3, 0),
    (4, "red", "cube", 0.1, 0.3, 0),
    (5, "red", "cube", 0.1, 0.3, 1),  # on top of block 4
    (6, "red", "cube", 0.25, 0.0, 0),  # lies at cell [1, 0, 0] when the head starts at (0.2, 0)
)


def _moved(demo: Demonstration) -> list[ObjectState]:
    """The blocks whose position differs between the first and the last keyframe."""
    first = {o.id: o.pose.position for o in demo.keyframes[0].objects}
    return [
        o
        for o in demo.keyframes[-1].objects
        if np.linalg.norm(np.subtract(o.pose.position, first[o.id])) > E / 2
    ]


def _refused(tmp_path: Path, cells: object, match: str, **kw: object) -> None:
    """Recording these cells is refused with a message matching `match`, and nothing is written."""
    out = tmp_path / "demo"
    kw.setdefault("scene_blocks", SCENE)
    kw.setdefault("at", (0.2, 0.0))
    with pytest.raises(RecordError, match=match):
        write_hand_demo(
            "build a castle of size 2 using red cubes",
            parse_cells(cells),
            out,
            render=False,
            **kw,  # type: ignore[arg-type]
        )
    assert not out.exists()
    assert list(tmp_path.iterdir()) == []


def test_records_a_normal_demonstration_with_images(tmp_path: Path) -> None:
    cells = [[0, 0, 0], [1, 0, 0], [1, 0, 1]]
    path = write_hand_demo(
        "build a castle of size 2 using red cubes", parse_cells(cells), tmp_path / "d", seed=4
    )
    demo = load_demonstration(path)  # validates the schema and that the images exist
    assert len(demo.keyframes) == 4 and len(demo.images) == 4
    start = np.array(demo.start_head)
    moved = _moved(demo)
    assert len(moved) == 3 and all((o.color, o.shape) == ("red", "cube") for o in moved)
    got = sorted(tuple(int(v) for v in np.round((np.array(o.pose.position) - start) / E)) for o in moved)
    assert got == sorted(tuple(c) for c in cells)
    assert any(o.color != "red" for o in demo.keyframes[0].objects)
    assert demo.generator is not None and demo.generator.program_source == ""


def test_blocks_named_in_the_cells_file_are_the_ones_placed(tmp_path: Path) -> None:
    cells = {"cells": [[0, 0, 0], [0, 0, 1]], "blocks": [4, 5]}
    # block 5 lies on block 4: taking 4 first is refused, taking 5 first is fine
    _refused(
        tmp_path, cells, r"step 1 \(cell \[0, 0, 0\]\): block 4 cannot be taken: block 5 lies on top of it"
    )
    path = write_hand_demo(
        "build a castle of size 2 using red cubes",
        parse_cells({"cells": [[0, 0, 0], [0, 0, 1]], "blocks": [5, 0]}),
        tmp_path / "ok",
        scene_blocks=SCENE,
        at=(-0.2, -0.2),
        render=False,
    )
    last = {o.id: o.pose.position for o in load_demonstration(path).keyframes[-1].objects}
    assert np.allclose(last[5], (-0.2, -0.2, Z0), atol=0.005)
    assert np.allclose(last[0], (-0.2, -0.2, Z0 + E), atol=0.005)


def test_refuses_a_block_that_floats(tmp_path: Path) -> None:
    _refused(
        tmp_path,
        [[0, -2, 0], [0, -2, 2]],
        r"step 2 \(cell \[0, -2, 2\]\): would float: nothing lies below it \(cell \[0, -2, 1\] is empty\)",
    )


def test_refuses_overlaps(tmp_path: Path) -> None:
    _refused(tmp_path, [[0, -1, 0], [0, -2, 0], [0, -1, 0]], r"step 3 .*overlaps the block placed at step 1")
    _refused(tmp_path, [[0, -1, 0], [1, 0, 0]], r"step 2 \(cell \[1, 0, 0\]\): overlaps block 6 \(red cube\)")


def test_refuses_cells_off_the_table(tmp_path: Path) -> None:
    _refused(tmp_path, [[0, -1, 0], [30, 0, 0]], r"step 2 \(cell \[30, 0, 0\]\): leaves the table")
    _refused(tmp_path, [[0, -1, -1]], r"step 1 .*below the table top")


def test_refuses_blocks_that_do_not_match_the_instruction(tmp_path: Path) -> None:
    _refused(
        tmp_path,
        {"cells": [[0, -1, 0], [1, -1, 0]], "blocks": [0, 2]},
        r"step 2 .*block 2 is a blue cube, but the instruction asks for red cubes",
    )
    _refused(
        tmp_path,
        {"cells": [[0, -1, 0]], "blocks": [3]},
        r"step 1 .*block 3 is a red lego, but the instruction asks for red cubes",
    )
    _refused(tmp_path, {"cells": [[0, -1, 0]], "blocks": [42]}, r"block 42 is not in the scene")
    _refused(
        tmp_path, {"cells": [[0, -1, 0], [1, -1, 0]], "blocks": [0, 0]}, r"step 2 .*already placed at step 1"
    )
    # without ids: the scene holds five red cubes (one of them under another), the sixth step finds none
    many = [[x, -1, 0] for x in range(-3, 3)]
    _refused(tmp_path, many, r"step 6 .*no free red cubes left in the scene \(5 match")
    # the studio's per-step picks must match the filter too
    _refused(tmp_path, [[0, -1, 0]], r"a blue dice does not match the instruction", kinds=[("blue", "dice")])


def test_a_random_scene_holds_enough_matching_blocks(tmp_path: Path) -> None:
    cells = [[x, 0, 0] for x in range(7)]
    path = write_hand_demo(
        "build a row of size 7 using any lego", parse_cells(cells), tmp_path / "d", seed=1, render=False
    )
    demo = load_demonstration(path)
    moved = _moved(demo)
    assert len(moved) == 7 and {o.shape for o in moved} == {"lego"}
    # same seed, same demonstration
    again = load_demonstration(
        write_hand_demo(
            "build a row of size 7 using any lego", parse_cells(cells), tmp_path / "e", seed=1, render=False
        )
    )
    assert again.keyframes == demo.keyframes


def test_refuses_a_bad_instruction_and_a_used_folder(tmp_path: Path) -> None:
    with pytest.raises(Exception, match="--instruction"):
        write_hand_demo("please", Placements(((0, 0, 0),)), tmp_path / "x", render=False)
    (tmp_path / "used").mkdir()
    (tmp_path / "used" / "demo.json").write_text("{}")
    with pytest.raises(Exception, match="already exists and is not empty"):
        write_hand_demo("build a tower of size 1", Placements(((0, 0, 0),)), tmp_path / "used", render=False)
    assert (tmp_path / "used" / "demo.json").read_text() == "{}"


@pytest.mark.parametrize(
    ("data", "message"),
    [
        ([[0, 0.5, 0]], r"cells.0.1 \(step 1\): expected an integer"),
        ([[0, 0, 0], [1, 0]], r"cells.1 \(step 2\): a cell is three integers"),
        ([], r"cells: expected at least 1"),
        ({"cells": [[0, 0, 0]], "blocks": [1, 2]}, r"blocks: 2 block ids for 1 cells"),
        ({"cells": [[0, 0, 0]], "blocks": ["a"]}, r"blocks.0 \(step 1\): expected an integer"),
        ({"cells": [[0, 0, 0]], "block": [1]}, r"block: unknown field"),
        ({"blocks": [1]}, r"cells: missing field"),
        ("cells", r"expected a list of cells"),
    ],
)
def test_bad_cells_files_name_the_field(data: object, message: str) -> None:
    with pytest.raises(CellsFileError, match=message):
        parse_cells(data, "C.json")


def test_unreadable_cells_files(tmp_path: Path) -> None:
    bad = tmp_path / "bad.json"
    bad.write_text("[[0, 0, 0],")
    with pytest.raises(CellsFileError, match=r"bad.json: not valid JSON"):
        load_cells_file(bad)
    with pytest.raises(CellsFileError, match=r"missing.json: cannot read the file"):
        load_cells_file(tmp_path / "missing.json")
    good = tmp_path / "good.json"
    good.write_text(json.dumps({"cells": [[0, 0, 0], [0, 0, 1]], "blocks": [3, 1]}))
    assert load_cells_file(good) == Placements(((0, 0, 0), (0, 0, 1)), (3, 1))


def test_the_physics_has_the_last_word(tmp_path: Path) -> None:
    # a plan that skipped the checks: its second block hangs in the air beside the first
    blocks = tuple(SCENE[:2])
    plan = HandPlan(
        read_instruction("build a castle of size 2 using red cubes"),
        HandScene((0.2, 0.0, Z0), blocks),
        ((0, (0, 0, 0), (0.2, 0.0, Z0)), (1, (1, 0, 1), (0.2 + E, 0.0, Z0 + E))),
    )
    with pytest.raises(RecordError, match=r"step 2 \(cell \[1, 0, 1\], block 1\): fell: came to rest"):
        record_plan(plan, "build a castle of size 2 using red cubes", 0, WorldConfig(), None)
