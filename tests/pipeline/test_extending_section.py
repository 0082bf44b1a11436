"""docs/extending.md, "A report section": a section of one's own added to SECTIONS is made by
`spg demo`'s job in report order (alongside pre-training when it says so, skipped by name) and
written into the report; one with nothing to show gives None."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

import pytest

import spg.pipeline.demo as demo
from spg.library import Library
from spg.parallel import ParallelConfig
from spg.pipeline.jobs import AlongsideJob, run_alongside
from spg.pipeline.report import ExtraSection, write_report
from spg.pipeline.sections import SECTIONS, RunSettings, SectionEntry


def demo_count_section(run_dir: Path, log: Callable[[str], None]) -> ExtraSection | None:
    """How many demonstrations the run learned from (None when it has none)."""
    found = sorted((run_dir / "data").rglob("demo.json"))
    log(f"{len(found)} demonstrations")
    if not found:
        return None
    return ExtraSection(
        "Demonstrations of this run", f"{len(found)} demonstrations", data={"demos": len(found)}
    )


def _entry(run: RunSettings) -> Callable[[Path, Callable[[str], None]], ExtraSection | None]:
    assert run.seed == 7
    return demo_count_section


def test_a_section_listed_in_sections_is_made_in_order_and_written(tmp_path, monkeypatch):
    monkeypatch.setattr(demo, "SECTIONS", (*SECTIONS, SectionEntry("demo_count", _entry, alongside=True)))
    cfg = demo.demo_config(7, images=False, parallel=ParallelConfig())
    assert cfg.extra_sections[-1] is demo_count_section and demo_count_section in cfg.alongside
    assert len(cfg.extra_sections) == len(SECTIONS) + 1
    skipped = demo.demo_config(7, images=False, parallel=ParallelConfig(), skip={"demo_count"})
    assert demo_count_section not in skipped.extra_sections
    with pytest.raises(ValueError, match="unknown report sections: demo_counts"):
        demo.demo_config(7, images=False, parallel=ParallelConfig(), skip={"demo_counts"})

    for n in (3, 4):
        folder = tmp_path / "data" / "I" / "tower" / f"tower_{n}_0"
        folder.mkdir(parents=True)
        (folder / "demo.json").write_text("{}")
    made = run_alongside(AlongsideJob(None, tmp_path, None, (demo_count_section,)))
    assert made.log == ("2 demonstrations",)
    section = made.sections[0]
    assert section is not None and section.data == {"demos": 2}
    html = write_report(tmp_path, eval_report=None, library=Library(), extra_sections=[section]).read_text()
    assert "Demonstrations of this run" in html and "2 demonstrations" in html


def test_a_section_with_nothing_to_show_gives_none(tmp_path):
    (tmp_path / "data").mkdir()
    made = run_alongside(AlongsideJob(None, tmp_path, None, (demo_count_section,)))
    assert made.sections == (None,) and made.log == ("0 demonstrations",)
