"""The scene file (--scene): validated field by field, simulated, and a RESULT.json accepted."""

import json

import pytest

from spg.demos.scene_file import SceneFileError, load_scene_file, parse_scene, scene_to_json


def _tower(n: int, x: float = 0.0) -> list[dict]:
    return [
        {"id": i, "color": "white", "shape": "dice", "position": [x, 0.0, 0.025 + 0.05 * i]} for i in range(n)
    ]


def test_a_standing_tower_loads_with_its_edge_and_ids(tmp_path):
    path = tmp_path / "s.json"
    path.write_text(json.dumps({"edge": 0.05, "objects": _tower(3)}))
    scene = load_scene_file(path)
    assert [b.id for b in scene.blocks] == [0, 1, 2] and scene.edge == 0.05
    assert scene.positions[2] == pytest.approx((0.0, 0.0, 0.125))


@pytest.mark.parametrize(
    ("edit", "field", "words"),
    [
        (lambda o: o[1].update(position=[0.0, 0.0]), "objects.1.position", "expected 3 numbers"),
        (lambda o: o[0].update(color="mauve"), "objects.0", "unknown"),
        (lambda o: o[0].update(position=[2.0, 0.0, 0.025]), "objects.0.position", "off the table"),
        (lambda o: o[1].update(position=[0.01, 0.0, 0.03]), "objects.1.position", "overlaps block 0"),
        (lambda o: o[1].update(id=0), "objects.1.id", "appears twice"),
        (lambda o: o[0].pop("shape"), "objects.0.shape", "missing field"),
    ],
)
def test_a_bad_scene_names_the_file_and_the_field(edit, field, words):
    objs = _tower(2)
    edit(objs)
    with pytest.raises(SceneFileError) as err:
        parse_scene({"objects": objs}, "scene.json")
    assert str(err.value).startswith(f"scene.json: {field}: ") and words in str(err.value)
    assert err.value.exit_code == 2


def test_a_floating_block_is_refused_after_simulation(tmp_path):
    objs = _tower(1) + [{"id": 5, "color": "red", "shape": "cube", "position": [0.3, 0.0, 0.125]}]
    path = tmp_path / "s.json"
    path.write_text(json.dumps({"objects": objs}))
    with pytest.raises(SceneFileError, match=r"does not stand as given: block 5"):
        load_scene_file(path)


def test_a_result_file_gives_its_final_scene(tmp_path):
    first = parse_scene({"objects": _tower(2)})
    result = {"edge": 0.05, "initial_scene": [], "final_scene": scene_to_json(0.05, first.blocks)["objects"]}
    path = tmp_path / "RESULT.json"
    path.write_text(json.dumps(result))
    again = load_scene_file(path)
    assert again.blocks == first.blocks
