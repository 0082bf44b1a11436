"""Library files: validated on load, never executed, written atomically."""

import json
import os

import pytest

from spg.concepts import paper_concepts_source
from spg.library import Library, LibraryError, Provenance, add_program, load_library, save_library


def paper_library():
    return add_program(Library(), paper_concepts_source(), "paper", Provenance(origin="paper"))


def test_round_trip_keeps_sources_and_provenance(tmp_path):
    lib = paper_library()
    save_library(lib, tmp_path / "lib.json")
    back = load_library(tmp_path / "lib.json")
    assert back.names == lib.names
    assert back.get("pyramid").concept.source == lib.get("pyramid").concept.source
    assert back.get("x").provenance.origin == "paper"


def test_a_program_in_the_file_that_leaves_the_language_is_rejected(tmp_path):
    p = tmp_path / "lib.json"
    save_library(paper_library(), p)
    raw = json.loads(p.read_text())
    raw["concepts"][0]["source"] = "def row(length, objects):\n    import os\n"
    p.write_text(json.dumps(raw))
    with pytest.raises(LibraryError, match="imports are not allowed"):
        load_library(p)


@pytest.mark.parametrize(
    "content, fragment",
    [
        ("{not json", "not a readable JSON"),
        ('{"concepts": [{"name": "a"}]}', "concepts.0.params"),
        ('{"format": "other/9"}', "field format"),
    ],
)
def test_malformed_files_name_path_and_field(tmp_path, content, fragment):
    p = tmp_path / "bad.json"
    p.write_text(content)
    with pytest.raises(LibraryError) as info:
        load_library(p)
    assert str(p) in str(info.value) and fragment in str(info.value)


def test_failed_write_leaves_the_old_library_intact(tmp_path, monkeypatch):
    p = tmp_path / "lib.json"
    small = add_program(Library(), "def row(n, objects):\n    keep_at_head(objects)\n", "a")
    save_library(small, p)
    before = p.read_text()

    def boom(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr(os, "replace", boom)
    with pytest.raises(KeyboardInterrupt):
        save_library(paper_library(), p)
    assert p.read_text() == before
    assert [f.name for f in tmp_path.iterdir()] == ["lib.json"]
