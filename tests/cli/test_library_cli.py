"""`spg library add|show` and the error contract (one line, non-zero exit, no traceback)."""

from spg.concepts import paper_concepts_source


def test_add_then_show(tmp_path, spg):
    prog = tmp_path / "paper.py"
    prog.write_text(paper_concepts_source())
    lib = tmp_path / "lib.json"
    out = spg("library", "add", lib, "--program", prog, check=True)
    assert "added row" in out.stdout.replace("\n", " ")
    shown = spg("library", "show", lib, "pyramid", check=True).stdout
    assert "def pyramid(height, objects):" in shown and "row(length=row_length" in shown


def test_bad_program_is_one_clear_error_and_library_untouched(tmp_path, spg):
    lib = tmp_path / "lib.json"
    good = tmp_path / "good.py"
    good.write_text("def dot(n, objects):\n    keep_at_head(objects)\n")
    spg("library", "add", lib, "--program", good, check=True)
    before = lib.read_text()
    for text, fragment in [
        ("import os\n", "imports are not allowed"),
        ("def f(n, objects):\n    open('/etc/passwd')\n", "unknown function 'open'"),
        ("def f(n, objects):\n    objects.clear()\n", "attribute access"),
        ("def f(n, objects):\n    while True:\n        pass\n", "`while` loops"),
    ]:
        bad = tmp_path / "bad.py"
        bad.write_text(text)
        proc = spg("library", "add", lib, "--program", bad, check=False)
        assert proc.returncode != 0
        assert fragment in proc.stderr and "Traceback" not in proc.stderr + proc.stdout
        assert lib.read_text() == before


def test_missing_library_file(tmp_path, spg):
    proc = spg("library", "show", tmp_path / "nope.json", check=False)
    assert proc.returncode == 1 and "no such library file" in proc.stderr
