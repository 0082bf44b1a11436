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
    # nothing half-written: the library and the index its first save wrote beside it (docs/scale.md)
    assert sorted(f.name for f in tmp_path.iterdir()) == ["lib.json", "lib.json.footprints"]


def test_a_saved_library_brings_its_index_and_a_broken_index_is_only_ignored(tmp_path):
    from spg.eval.reference import paper_library
    from spg.library.store import footprints_path, load_library, save_library
    from spg.plan.footprints import FootprintStore

    lib = paper_library("I")
    path = tmp_path / "lib.json"
    save_library(lib, path)
    side = footprints_path(path)
    assert side.name == "lib.json.footprints"
    store = FootprintStore()
    assert store.merge_json(json.loads(side.read_text())) and len(store) >= 3 * len(lib.names)
    assert load_library(path) == lib
    side.write_text("{not json")
    assert load_library(path) == lib  # a cache: unreadable, it costs time, never the library


def test_a_large_library_loads_like_a_small_one(tmp_path):
    from spg.eval.reference import paper_library
    from spg.library.store import load_library, save_library
    from spg.library.synthetic import with_synthetic

    lib = with_synthetic(paper_library("I"), 600)
    path = tmp_path / "lib.json"
    save_library(lib, path, index=False)
    back = load_library(path)
    assert back == lib and len(back.names) == 615
    # each concept keeps the line numbers of its own source (errors point into it)
    assert all(e.concept.node.lineno == 1 for e in back.entries[15:])
