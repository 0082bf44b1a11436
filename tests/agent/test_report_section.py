"""The "Instruction following" report section: the paper's three examples, pictures, all checks met."""

from spg.library import Library
from spg.pipeline.report import write_report
from spg.pipeline.sections.instruction_following import instruction_following_section


def test_section_shows_the_three_examples_with_pictures_and_checks(tmp_path):
    section = instruction_following_section(tmp_path, lambda _m: None)
    assert section is not None and section.title == "Instruction following"
    assert len(section.images) == 3 and all(p.stat().st_size > 1000 for _, p in section.images)
    examples = [d for d in section.data if "call" in d]
    calls = [d["call"] for d in examples]
    assert calls[0] == "staircase(5, filter('any', 'any'))" and calls[2] == "tower(6, filter('any', 'any'))"
    assert calls[1].startswith("tower(") and calls[1].endswith(", filter('green', 'dice'))")
    assert all(c["satisfied"] for d in examples for c in d["checks"]) and "✗" not in section.text
    corpus = next(d["corpus"] for d in section.data if "corpus" in d)
    assert corpus["dev"]["total"] >= 250 and corpus["heldout2"]["total"] >= 150
    assert (
        "heldout2, second held-out part" in section.text
        and "read exactly (call and constraints)" in section.text
    )
    assert "understood: Build a staircase of size 5" in section.text
    html = write_report(tmp_path, eval_report=None, library=Library(), extra_sections=[section]).read_text()
    assert "Instruction following" in html and html.count("data:image/png") >= 3
