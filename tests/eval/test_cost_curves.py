"""The cost curves: every point measured, learned programs really learned, the plot and the section written."""

from __future__ import annotations

from spg.eval.cost_curves import CurvesConfig, library_of, measure, plot_curves, synthetic_program
from spg.pipeline.sections.cost_curves import cost_curves_section, lines

TINY = CurvesConfig(
    workers=(1, 2),
    eval_concepts=("tower",),
    library_sizes=(9,),
    unpruned_max=9,
    demo_sizes=(3, 6),
)


def test_synthetic_concepts_are_distinct_and_the_library_has_the_size():
    assert len({synthetic_program(k) for k in range(40)}) == 40
    lib = library_of(12)
    assert (
        len(lib.names) == 12
        and len(library_of(1000).names) == 1000
        and {"tower", "row", "syn_0000", "syn_0002"} <= set(lib.names)
    )


def test_every_point_is_measured_and_plotted(tmp_path):
    logged: list[str] = []
    curves = measure(TINY, log=logged.append)
    assert [p.workers for p in curves.eval] == [1, 2]
    assert all(p.tasks == 3 and p.seconds > 0 for p in curves.eval)  # tower at sizes 3, 4, 5
    assert (
        curves.eval[0].ratio == 1.0
        and curves.eval[1].ratio == curves.eval[1].seconds / curves.eval[0].seconds
    )
    assert [(p.concepts, p.pruned) for p in curves.library] == [(9, True), (9, False)]
    assert all(p.learned for p in curves.library)  # staircase found with every library
    assert [p.sizes for p in curves.demo_size] == [(3, 4, 5), (5, 6, 7)]
    assert all(p.learned for p in curves.demo_size)
    assert sum("learned=True" in m for m in logged) == 4
    png = plot_curves(curves, tmp_path / "c.png")
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    table = lines(curves)
    assert "evaluation against workers:" in table and len(table) == (2 + 2) + 1 + (2 + 2) + 1 + (2 + 2)


def test_the_report_section_has_the_plot_and_the_numbers(tmp_path):
    small = CurvesConfig(
        workers=(1,), eval_concepts=("row",), library_sizes=(9,), unpruned_max=0, demo_sizes=(3,)
    )
    sec = cost_curves_section(tmp_path, lambda _m: None, small)
    assert sec.title == "Cost curves" and sec.preformatted
    ((caption, png),) = sec.images
    assert png == tmp_path / "scale" / "cost_curves.png" and png.is_file()
    assert sec.data["eval"][0]["tasks"] == 3 and sec.data["library"][0]["learned"] is True
    assert "learning row against demonstration size:" in sec.text
