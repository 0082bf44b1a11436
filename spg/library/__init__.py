"""The concept library: primitives + learned concepts, persisted as a validated JSON file."""

from spg.library.store import (
    Library,
    LibraryEntry,
    LibraryError,
    Provenance,
    add_program,
    load_library,
    save_library,
)

__all__ = [
    "Library",
    "LibraryEntry",
    "LibraryError",
    "Provenance",
    "add_program",
    "load_library",
    "save_library",
]
