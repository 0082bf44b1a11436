"""Messages print whole: rich markup never eats a bracketed word such as `[ray]` or `[replay]`."""

from __future__ import annotations

import io
import sys

import pytest
from rich.console import Console

from spg.cli import main as cli_main
from spg.cli.console import stderr_console, stdout_console, styled
from spg.concepts import paper_concepts_source
from spg.core.errors import BadInputError
from spg.library import Library, save_library
from spg.library.store import add_program
from tests.cli.conftest import run_in_process

BRACKETS = "pip install 'spg[ray]' or 'spg[replay]'; [bold]not bold[/] and [red]not red[/]"


def test_the_consoles_print_brackets_as_they_are():
    for make in (stdout_console, stderr_console):
        console = make()
        with console.capture() as captured:
            console.print(BRACKETS)
            console.print(styled(("ok", "green"), f" {BRACKETS}"))
        assert captured.get() == f"{BRACKETS}\nok {BRACKETS}\n"


def test_styled_keeps_its_pieces_and_styles_them():
    text = styled("a [x] ", ("b [y]", "bold"), " c")
    assert text.plain == "a [x] b [y] c"
    assert [(text.plain[s.start : s.end], str(s.style)) for s in text.spans] == [("b [y]", "bold")]
    buf = io.StringIO()
    Console(file=buf, force_terminal=True, color_system="standard", markup=False).print(text)
    assert "\x1b[1mb [y]\x1b[0m" in buf.getvalue()


@pytest.mark.parametrize(
    ("error", "code"), [(BadInputError(BRACKETS), 2), (ValueError(BRACKETS), 1), (RuntimeError(BRACKETS), 70)]
)
def test_an_error_with_brackets_prints_whole(monkeypatch, capsys, error, code):
    def fail(**_kwargs):
        raise error

    monkeypatch.setattr(cli_main, "app", fail)
    monkeypatch.setattr(cli_main, "_register", lambda: None)
    monkeypatch.setattr(sys, "argv", ["spg"])
    with pytest.raises(SystemExit) as exit_:
        cli_main.run()
    err = capsys.readouterr().err
    lead = "internal error (RuntimeError):" if code == 70 else "error:"  # 70: a bug of ours, not the input
    assert exit_.value.code == code and err == f"{lead} {BRACKETS}\n"


def test_a_missing_file_with_brackets_in_its_name_is_named_whole(tmp_path):
    out = run_in_process("library", "show", tmp_path / "lib[ray].json")
    assert out.returncode != 0
    assert "lib[ray].json" in out.stderr, out.stderr


def test_eval_on_ray_without_ray_says_how_to_install_it(tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "ray", None)  # `import ray` raises ImportError
    lib = tmp_path / "lib.json"
    save_library(add_program(Library(), paper_concepts_source(), "paper_concepts.spg"), lib)
    out = run_in_process(
        "eval",
        "--library",
        lib,
        "--datasets",
        "I",
        "--concepts",
        "tower",
        "--per-size",
        "1",
        "--backend",
        "ray",
    )
    assert out.returncode == 2, out.stderr
    assert out.stderr == (
        "error: --backend ray needs Ray, which is an optional extra: pip install 'spg[ray]' (or pip install ray)\n"
    )


def test_help_names_the_extras_whole():
    out = run_in_process("eval", "--help")
    assert out.returncode == 0
    assert "pip install 'spg[ray]'" in " ".join(out.stdout.split())


def _help_texts():
    """(command path, what, text) of every command's and option's help, as typer renders them."""
    import typer

    from spg.cli.app import app
    from spg.cli.lazy_commands import register_for

    register_for(["every"])  # not a command's name: every command module registers itself

    def walk(command, path):
        yield path, "help", command.help or ""
        for p in command.params:
            yield path, f"--{p.name}", getattr(p, "help", None) or ""
        for name, sub in getattr(command, "commands", {}).items():
            yield from walk(sub, f"{path} {name}")

    return list(walk(typer.main.get_command(app), "spg"))


def test_every_help_text_keeps_its_brackets_under_rich_markup():
    from rich.text import Text

    texts = _help_texts()
    assert len({path for path, _, _ in texts}) > 20 and any("spg\\[ray]" in t for _, _, t in texts)
    # typer renders help as rich markup: a bracketed word must be escaped (\[) to print at all
    eaten = [(path, what) for path, what, t in texts if Text.from_markup(t).plain != t.replace("\\[", "[")]
    assert eaten == []
    # the check sees an unescaped bracketed word (the record command's --cells help once lost "[ids...]")
    assert Text.from_markup('"blocks": [ids...]').plain != '"blocks": [ids...]'


def test_the_record_help_shows_the_blocks_list_whole(monkeypatch):
    monkeypatch.setenv("COLUMNS", "400")  # one line per option: nothing wrapped between the brackets
    out = run_in_process("demos", "record", "--help")
    assert out.returncode == 0 and '"blocks": [ids...]}' in out.stdout, out.stdout
