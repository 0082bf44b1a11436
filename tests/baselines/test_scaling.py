"""The stored data-scaling measurement: merged results, the table, the figure, the report section."""

from spg.baselines.scaling import load_results, save_results, table_lines
from spg.pipeline.sections.baseline_scaling import scaling_section


def _row(i1: float, i3: float) -> dict:
    return {
        f"{d} {k}": {"iou": v, "se": 0.01, "mse_e3": 1.0, "n": 30}
        for d, v in (("I", i1), ("III", i3))
        for k in ("simple", "complex")
    }


def test_results_merge_table_and_section(tmp_path):
    path = tmp_path / "scaling.json"
    assert load_results(path) == {"points": {}, "spg": None}
    assert scaling_section(tmp_path, lambda m: None, path) is None
    data = load_results(path)
    training = {"train_error": 0.05, "val_error": 0.1, "train_iou": 0.97, "steps": 900, "seconds": 300.0}
    data["points"]["45"] = {"training": training, "rows": {"SD": _row(0.5, 0.2), "SD+G": _row(0.8, 0.3)}}
    save_results(data, path)
    data = load_results(path)
    data["points"]["450"] = {"training": training, "rows": {"SD+G": _row(0.9, 0.31)}}
    data["spg"] = {"demonstrations": 45, **_row(0.99, 0.97)}
    save_results(data, path)
    lines = table_lines(load_results(path))
    assert [ln.split()[:2] for ln in lines[1:]] == [
        ["45", "SD"],
        ["45", "SD+G"],
        ["450", "SD+G"],
        ["45", "SPG"],
    ]
    assert "0.800" in lines[2] and "0.050" in lines[2]
    sec = scaling_section(tmp_path, lambda m: None, path)
    assert sec is not None and sec.title == "Baseline data scaling"
    ((caption, png),) = sec.images
    assert png.is_file() and png.stat().st_size > 1000 and "not in this run" in sec.text
