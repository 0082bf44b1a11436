"""Datasets I, II, III: layout, renamed concepts, sizes."""

from __future__ import annotations

from pathlib import Path

import pytest

from spg.demos.datasets import DATASET_SIZES, dataset_name, write_datasets
from spg.demos.schema import load_demonstration


def test_layout_and_renaming(tmp_path: Path) -> None:
    """I/tower/tower_<size>_0, II/rewot/rewot_<size>_0 with the same scenes, III sizes 6-10."""
    out = write_datasets(
        tmp_path, 0, which=("I", "II", "III"), concepts=("tower",), render=False, progress=False
    )
    assert [p.relative_to(tmp_path).as_posix() for p in out["I"]] == [
        f"I/tower/tower_{s}_0/demo.json" for s in (3, 4, 5)
    ]
    assert [p.parent.name for p in out["II"]] == ["rewot_3_0", "rewot_4_0", "rewot_5_0"]
    assert [p.parent.name for p in out["III"]] == [f"tower_{s}_0" for s in range(6, 11)]
    one, two = load_demonstration(out["I"][0]), load_demonstration(out["II"][0])
    assert "rewot" in two.instruction and "tower" not in two.instruction
    assert one.keyframes == two.keyframes
    assert len(load_demonstration(out["III"][-1]).keyframes) == 11


def test_names_and_errors(tmp_path: Path) -> None:
    """Dataset names: reversed only in II; unknown datasets are refused."""
    assert dataset_name("II", "arch_bridge") == "egdirb_hcra" and dataset_name("I", "x") == "x"
    assert DATASET_SIZES["III"] == (6, 7, 8, 9, 10)
    with pytest.raises(ValueError, match="unknown dataset 'IV'"):
        write_datasets(tmp_path, 0, which=("IV",), progress=False)
