"""The main job's work alongside pre-training: another process, same results, logs brought back."""

from __future__ import annotations

import os

import pytest

from spg.parallel import in_background
from spg.pipeline.demo_job import DemoConfig
from spg.pipeline.jobs import AlongsideJob, run_alongside
from tests.eval.alongside_parts import counts_demos, ends_pre_training, makes_nothing, writes_a_file


def test_alongside_work_runs_in_another_process_in_order_and_logs_come_back(tmp_path):
    (tmp_path / "data" / "I").mkdir(parents=True)
    job = AlongsideJob(None, tmp_path, counts_demos, (writes_a_file, makes_nothing))
    got = in_background(run_alongside, job).result(timeout=120)
    assert got.baselines == ((), ("1 dataset folders",))
    assert [s.title if s else None for s in got.sections] == ["A", None]
    assert got.sections[0] is not None and got.sections[0].text != f"made by process {os.getpid()}"
    assert (tmp_path / "a.txt").read_text() == "a"
    assert got.log == ("scoring no baseline", "writing a.txt", "nothing to show")
    assert [w for w, _ in got.seconds] == [
        "baselines SD, SD+G (load the stored models, train one only if none is stored; evaluate)",
        "report section: A",
        "report section: makes_nothing",
    ]
    here = run_alongside(job)
    assert (here.baselines, [s.title if s else None for s in here.sections]) == (got.baselines, ["A", None])


def test_once_pre_training_ends_nothing_new_starts(tmp_path):
    (tmp_path / "data").mkdir()
    sections = (ends_pre_training, writes_a_file, makes_nothing)
    job = AlongsideJob(None, tmp_path, None, sections, stop_file=tmp_path / "stop")
    got = in_background(run_alongside, job).result(timeout=120)
    assert [s.title for s in got.sections if s] == ["B"] and not (tmp_path / "a.txt").exists()
    late = run_alongside(AlongsideJob(None, tmp_path, counts_demos, sections, stop_file=tmp_path / "stop"))
    assert late.baselines is None and late.sections == () and late.seconds == ()


def test_a_section_run_alongside_must_be_one_of_the_reports():
    with pytest.raises(ValueError, match="writes_a_file"):
        DemoConfig(neural=False, alongside=(writes_a_file,))
    DemoConfig(neural=False, extra_sections=(writes_a_file,), alongside=(writes_a_file,))
