"""The README's code blocks, run: every `spg …` command for real, in the order written, in an empty
folder (so `spg demos generate` writes what `spg learn` reads), each checked for exit 0 and for what
the README says it gives; a file the README writes (`cat > FILE <<'EOF'`) is written. The commands
that cannot run in a test are checked another way: `make demo` / `make test` resolve (`make -n`,
which runs nothing) to a fresh venv, the install and `spg demo` / pytest, which is also where
`. .venv/bin/activate` comes from. A README line this test does not know fails it, and so does a
README over 250 lines (issue 25).

The neural modules `spg learn` uses by default are the suite's small pre-training run (`small_run`,
made once per test run) through $SPG_NEURAL_DIR, so nothing is trained here.
"""

from __future__ import annotations

import json
import re
import shlex
import subprocess
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import pytest

from spg.concepts import paper_concepts
from spg.demos.schema import load_demonstration
from spg.library import Library, load_library
from spg.library.store import add_program, save_library
from tests.cli.conftest import run_in_process

ROOT = Path(__file__).resolve().parents[2]
README = ROOT / "README.md"
FENCE = re.compile(r"^```(\w*)\n(.*?)^```", re.S | re.M)
HEREDOC = re.compile(r"^cat > (?P<name>\S+) <<'(?P<end>\w+)'$")


@dataclass(frozen=True)
class Step:
    """One README line (or heredoc): its text, its words, and a heredoc's file name and content."""

    line: str
    words: tuple[str, ...] = ()
    file: str = ""
    text: str = ""


def tour(markdown: str) -> list[Step]:
    """The steps of the README's shell blocks (``` and ```bash; ```text and ```python are not run)."""
    steps: list[Step] = []
    for lang, body in FENCE.findall(markdown):
        if lang not in ("", "bash"):
            continue
        lines = body.replace("\\\n", " ").splitlines()
        i = 0
        while i < len(lines):
            line = lines[i].strip()
            i += 1
            if not line or line.startswith("#"):
                continue
            here = HEREDOC.match(line)
            if here:
                end = lines.index(here["end"], i)
                steps.append(Step(line, file=here["name"], text="\n".join(lines[i:end]) + "\n"))
                i = end + 1
                continue
            steps.append(Step(line, tuple(shlex.split(line, comments=True))))
    return steps


def _option(words: tuple[str, ...], name: str, default: str = "") -> str:
    return words[words.index(name) + 1] if name in words else default


def _promise(line: str) -> list[str]:
    """The statements a `# -> a; b; c` comment promises, without indentation."""
    if "# ->" not in line:
        return []
    tail = line.split("# ->", 1)[1]
    return [s.strip() for s in re.split(r"(?<=:) |; ", tail) if s.strip()]


Check = Callable[[Step, subprocess.CompletedProcess[str], Path], None]


def _demos(step: Step, proc: subprocess.CompletedProcess[str], cwd: Path) -> None:
    """Keyframes, RGB-D images and the JSON for each size and count."""
    w = step.words
    concept, out = _option(w, "--concept"), cwd / _option(w, "--out")
    for n in _option(w, "--sizes").split(","):
        for k in range(int(_option(w, "--count", "3"))):
            folder = out / f"{concept}_{n}_{k}"
            demo = load_demonstration(folder / "demo.json")
            assert len(demo.keyframes) >= 2, folder
            for kind in ("rgb", "depth"):
                assert (folder / f"keyframe_00_{kind}.png").read_bytes()[:4] == b"\x89PNG", (folder, kind)


def _learn(step: Step, proc: subprocess.CompletedProcess[str], cwd: Path) -> None:
    """The concept of the folder is in the library, as the comment's program when it gives one."""
    name = Path(step.words[2]).name
    concept = load_library(cwd / _option(step.words, "--library")).get(name).concept
    body = [s.strip() for s in concept.source.splitlines()[1:] if s.strip()]
    promised = _promise(step.line)
    assert not promised or body == promised, (body, promised)
    assert "saved to" in proc.stdout


def _show(step: Step, proc: subprocess.CompletedProcess[str], cwd: Path) -> None:
    assert f"def {step.words[4]}(" in proc.stdout


def _plan(step: Step, proc: subprocess.CompletedProcess[str], cwd: Path) -> None:
    """Top-k plans with rewards, and the picture."""
    assert "explains all" in proc.stdout and "staircase(4" in proc.stdout, proc.stdout
    assert (cwd / _option(step.words, "--png")).read_bytes()[:4] == b"\x89PNG"


def _execute(step: Step, proc: subprocess.CompletedProcess[str], cwd: Path) -> None:
    """RESULT.json has edge, initial/final scenes, actions; everything stands."""
    result = json.loads((cwd / _option(step.words, "--out")).read_text())
    assert {"edge", "initial_scene", "final_scene", "actions"} <= set(result)
    assert result["error"] == "" and result["all_supported"] and result["placements"], result["error"]
    if "--png" in step.words:
        assert (cwd / _option(step.words, "--png")).read_bytes()[:4] == b"\x89PNG"


def _eval(step: Step, proc: subprocess.CompletedProcess[str], cwd: Path) -> None:
    """The table beside the paper's rows, over the tasks asked for."""
    n = len(_option(step.words, "--concepts").split(","))
    assert f"{n} tasks in" in proc.stdout and "GPT-4" in proc.stdout, proc.stdout


CHECKS: dict[tuple[str, ...], Check] = {
    ("demos", "generate"): _demos,
    ("learn",): _learn,
    ("library", "show"): _show,
    ("plan",): _plan,
    ("execute",): _execute,
    ("eval",): _eval,
}


def _check_for(words: tuple[str, ...]) -> Check:
    for path, check in CHECKS.items():
        if words[1 : 1 + len(path)] == path:
            return check
    raise AssertionError(f"README runs `{' '.join(words)}`: say in CHECKS what it gives")


def _make_n(target: str, venv: Path) -> str:
    proc = subprocess.run(
        ["make", "-n", "-C", str(ROOT), target, f"VENV={venv}"], capture_output=True, text=True, timeout=30
    )
    assert proc.returncode == 0, proc.stderr
    return proc.stdout


def _not_run(step: Step, tmp: Path) -> None:
    """The lines a test cannot run, checked without running them."""
    venv = tmp / "fresh" / ".venv"
    words = step.words
    if words[:1] == ("make",) and words[1:2] in (("demo",), ("test",)):
        plan = _make_n(words[1], venv)
        assert f"-m venv {venv}" in plan and "pip install" in plan and "torch==2.13.0" in plan
        assert (f"{venv}/bin/spg demo" if words[1] == "demo" else f"{venv}/bin/python -m pytest") in plan
    elif words == (".", ".venv/bin/activate"):  # make test / make demo create the venv it activates
        assert "VENV   ?= .venv" in (ROOT / "Makefile").read_text()
        assert f"-m venv {venv}" in _make_n("test", venv)
    else:
        raise AssertionError(f"README line `{step.line}` is neither an spg command nor checked here")


def test_the_readme_is_short_and_its_tour_runs(tmp_path, monkeypatch, small_run):
    text = README.read_text()
    assert len(text.splitlines()) < 250
    steps = tour(text)
    assert sum(s.words[:1] == ("spg",) for s in steps) >= 8
    monkeypatch.setenv("SPG_NEURAL_DIR", str(small_run[0]))
    work = tmp_path / "tour"
    work.mkdir()
    monkeypatch.chdir(work)
    for step in steps:
        if step.file:
            (work / step.file).write_text(step.text)
        elif step.words[:1] == ("spg",):
            proc = run_in_process(*step.words[1:])
            assert proc.returncode == 0, f"`{step.line}`:\n{proc.stdout}\n{proc.stderr}"
            _check_for(step.words)(step, proc, work)
        else:
            _not_run(step, tmp_path)


def test_the_tour_reader_finds_commands_files_and_promises() -> None:
    steps = tour(
        "```bash\nspg learn data/x --library l.json   # -> for i in range(n): a(i); b()\n"
        "cat > f.spg <<'EOF'\ndef f(n, objects):\n    pass\nEOF\nmake demo\n```\n```text\nnot run\n```\n"
    )
    assert [s.words[:2] for s in steps] == [("spg", "learn"), (), ("make", "demo")]
    assert steps[1].file == "f.spg" and steps[1].text == "def f(n, objects):\n    pass\n"
    assert _promise(steps[0].line) == ["for i in range(n):", "a(i)", "b()"]
    with pytest.raises(AssertionError, match="neither an spg command"):
        _not_run(Step("rm -rf data", ("rm", "-rf", "data")), Path("/nonexistent"))
    with pytest.raises(AssertionError, match="say in CHECKS"):
        _check_for(("spg", "studio"))


def test_the_checks_fail_on_what_the_readme_does_not_promise(tmp_path) -> None:
    done = subprocess.CompletedProcess(["spg"], 0, "saved to lib.json\n", "")
    line = "spg learn data/staircase --library lib.json   # -> for i in range(n): tower(i + 1, objects); move_head('right')"
    step = Step(line, tuple(shlex.split(line, comments=True)))
    tower = paper_concepts()["tower"].source + "\n"
    stair = "def staircase(n, objects):\n    for i in range(n):\n        tower(i + 1, objects)\n        move_head('{}')\n"
    for way, ok in (("right", True), ("back", False)):  # the promised staircase, then one climbing backwards
        text = tower + stair.format(way)
        save_library(add_program(Library(), text, "x.spg"), tmp_path / "lib.json")
        if ok:
            _learn(step, done, tmp_path)
        else:
            with pytest.raises(AssertionError):
                _learn(step, done, tmp_path)
    run = Step("spg execute --out r.json", ("spg", "execute", "--out", "r.json"))
    result = {
        "edge": 0.05,
        "initial_scene": [],
        "final_scene": [],
        "actions": [],
        "error": "",
        "placements": [{}],
    }
    for standing, ok in ((True, True), (False, False)):
        (tmp_path / "r.json").write_text(json.dumps({**result, "all_supported": standing}))
        if ok:
            _execute(run, done, tmp_path)
        else:
            with pytest.raises(AssertionError):
                _execute(run, done, tmp_path)
