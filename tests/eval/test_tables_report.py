"""The paper's tables carry its numbers; the HTML report is self-contained and complete."""

from __future__ import annotations

import json
import re

from rich.console import Console

from spg.concepts import CURRICULUM, paper_concepts
from spg.eval.tables import MEASURED, markdown_table, paper_tables, rich_table, tables_json
from spg.pipeline.pictures import PictureConfig, concept_pictures, structure_picture
from spg.pipeline.report import ExtraSection, write_report


def test_tables_hold_the_papers_numbers(small_report):
    md = "".join(markdown_table(t) for t in paper_tables(small_report))
    for number in (
        "0.83",
        "0.33",
        "0.78",
        "0.96 ± 0.00",
        "2.06 ± 1.02",
        "13.50 ± 1.65",
        "7.27",
        "5.74",
        "63.25",
        "74.72",
        "0.88",
        "21.29",
        "22.73",
        "NA",
    ):
        assert number in md, number
    data = tables_json(small_report)
    assert [t["key"] for t in data] == ["table1", "table2", "table3", "table4"]
    for t in data:
        assert t["rows"][0]["model"] == MEASURED and t["rows"][0]["source"] == "measured"
        assert all(r["source"] == "reported" for r in t["rows"][1:])
    assert data[0]["rows"][0]["values"] == [1.0, 1.0]
    json.dumps(data, allow_nan=False)
    console = Console(record=True, width=160)
    for t in paper_tables(small_report):
        console.print(rich_table(t))
    assert "SPG (paper)" in console.export_text()


def test_tables_without_a_report_show_dashes():
    t = paper_tables(None)[3]
    assert t.rows[0].cells == ("—",) * 6


def test_report_self_contained(tmp_path, small_report, paper_libs):
    concepts = paper_concepts()
    pics = concept_pictures(
        concepts, ["tower", "pyramid"], tmp_path / "pics", sizes=(4, 8), config=PictureConfig(physics=False)
    )
    plot = structure_picture(
        concepts, "x(3, filter('blue', 'lego'))", tmp_path / "x.png", PictureConfig(physics=False)
    )
    path = write_report(
        tmp_path / "run",
        eval_report=small_report,
        library=paper_libs,
        timings={"evaluate": 1.5},
        pictures=pics,
        extra_sections=[
            ExtraSection(
                "MCTS variants", "accuracy vs budget", (("plot", plot),), {"mcts+l+p": [[4000, 0.933]]}
            )
        ],
    )
    text = path.read_text()
    assert path.name == "report.html" and (tmp_path / "run" / "report.json").exists()
    assert "http://" not in text and "https://" not in text
    assert 'src="file' not in text and "<script" not in text
    srcs = re.findall(r'src="([^"]*)"', text)
    assert len(srcs) == 5 and all(s.startswith("data:image/png;base64,") for s in srcs)
    assert "<link" not in text and "<style>" in text
    for name in CURRICULUM:
        assert f"<h4>{name}(" in text, name
    assert "<h4>rewot(" in text and "keep_at_head" in text
    assert "Table 3: OOD Performance" in text and "MCTS variants" in text and "0.933" in text
    json.loads((tmp_path / "run" / "report.json").read_text())
