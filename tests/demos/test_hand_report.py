"""The report section "Taught by showing": recorded by cells, learned, executed exactly at unseen sizes."""

from __future__ import annotations

from pathlib import Path

from spg.pipeline.sections.hand_demos import TEST_SIZES, hand_demos_section


def test_section_learns_both_concepts_and_builds_larger_castles_exactly(tmp_path: Path) -> None:
    messages: list[str] = []
    section = hand_demos_section(tmp_path, messages.append)
    assert section is not None and messages
    tower, castle = section.data["programs"]
    assert (
        tower.startswith("def tower(")
        and castle.startswith("def castle(")
        and "tower(" in castle.split(":", 1)[1]
    )
    rows = section.data["executions"]
    assert [r["blocks"] for r in rows] == [2 * n for n in TEST_SIZES]
    assert all(r["exact cells"] and r["all standing"] for r in rows)
    assert all(path.is_file() for _, path in section.images)
    assert (tmp_path / "hand_demos" / "library.json").is_file()
