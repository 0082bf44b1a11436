"""The "Goal-conditioned planning" report section: the paper's two scenarios, before | after, plans listed."""

from spg.library import Library
from spg.pipeline.report import write_report
from spg.pipeline.sections.goal_planning import goal_planning_section


def test_section_shows_both_scenarios_executed(tmp_path):
    section = goal_planning_section(tmp_path, lambda _m: None)
    assert section is not None and section.title == "Goal-conditioned planning"
    assert len(section.images) == 2 and all(p.stat().st_size > 1000 for _, p in section.images)
    assert [d["goal_satisfied"] for d in section.data] == [True, True]
    assert [len(d["moves"]) for d in section.data] == [4, 3]
    assert "2. take the green cube 1 off the tower" in section.text and "FAILED" not in section.text
    html = write_report(tmp_path, eval_report=None, library=Library(), extra_sections=[section]).read_text()
    assert "Goal-conditioned planning" in html and html.count("data:image/png") >= 2
