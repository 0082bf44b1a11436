"""Macro footprints cached by content, across sizes, demonstrations, tables and runs.

A concept's footprint at given sizes (the cells its program fills, relative to the head) depends
only on its source and on the sources of the concepts it calls. `concept_keys` names each
concept by a digest of exactly that, so a footprint computed once — for one demonstration, one
library, one process — serves every later one with the same definitions, whatever the library
around it. `FootprintStore` holds them: one per process by default (`SHARED_FOOTPRINTS`), saved
beside a library file and read back with it (spg.library.store), so a large library is not
re-executed concept by concept on every `spg learn`.

A value is the offsets (a tuple of cells), an int m ("needs more than m blocks"), or False (the
program fails at those sizes).
"""

from __future__ import annotations

import gc
import hashlib
import json
from collections.abc import Iterator, Mapping
from contextlib import contextmanager
from typing import Any

from spg.lang import ConceptDef
from spg.world.lattice import Cell

Offsets = tuple[Cell, ...]
Sizes = tuple[int, ...]
Footprint = Offsets | int | bool
STORE_FORMAT = "spg-footprints/1"


@contextmanager
def collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector while many small objects are made.

    Parsing or indexing 10 000 concepts allocates millions of objects that all stay alive; every
    collection would walk all of them again, which costs more than the work itself (a 10 000
    concept library: 11 s to load instead of 4, 5 s to index instead of 1). Nothing made there
    is cyclic garbage, so pausing loses nothing; the collector's state is restored afterwards.
    """
    was = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if was:
            gc.enable()


def concept_keys(concepts: Mapping[str, ConceptDef]) -> dict[str, str]:
    """A digest per concept of its source and (recursively) of the concepts it calls.

    Each definition remembers its digest with the callee definitions it was computed from; it is
    reused while the library maps those names to the very same definitions (a loaded library's
    keys are computed once, when it is loaded).
    """
    keys: dict[str, str] = {}

    def key(name: str, stack: frozenset[str]) -> str:
        hit = keys.get(name)
        if hit is not None:
            return hit
        c = concepts[name]
        memo = c.__dict__.get("_spg_key")
        if memo is not None and all(concepts.get(n) is d for n, d in memo[1]):
            keys[name] = memo[0]
            return memo[0]
        callees = sorted(n for n in c.calls() if n in concepts and n != name and n not in stack)
        h = hashlib.sha1(c.source.encode())
        for n in callees:
            h.update(key(n, stack | {name}).encode())
        keys[name] = h.hexdigest()[:20]
        object.__setattr__(c, "_spg_key", (keys[name], tuple((n, concepts[n]) for n in callees)))
        return keys[name]

    for name in concepts:
        key(name, frozenset())
    return keys


def _encode(value: Footprint) -> Any:
    return [list(c) for c in value] if isinstance(value, tuple) else value


def _decode(value: Any) -> Footprint:
    if isinstance(value, list):
        return tuple((int(c[0]), int(c[1]), int(c[2])) for c in value)
    if isinstance(value, bool):
        return value
    return int(value)


class FootprintStore:
    """Footprints by (edge, concept key, sizes); mergeable, saved and loaded as JSON."""

    def __init__(self) -> None:
        self._data: dict[tuple[float, str], dict[Sizes, Footprint]] = {}
        self.rows: dict[tuple[float, str, Sizes], tuple[int, ...]] = {}  # spg.plan.library_index rows
        self.changed = False

    def __len__(self) -> int:
        return sum(len(v) for v in self._data.values())

    def get(self, edge: float, key: str, sizes: Sizes) -> Footprint | None:
        """The stored footprint, or None when it was never computed."""
        entry = self._data.get((edge, key))
        return None if entry is None else entry.get(sizes)

    def put(self, edge: float, key: str, sizes: Sizes, value: Footprint) -> None:
        """Store one footprint."""
        self._data.setdefault((edge, key), {})[sizes] = value
        self.changed = True

    def to_json(self, keys: set[str] | None = None) -> dict[str, Any]:
        """The store (only the concepts `keys`, when given) as JSON-ready data."""
        entries = [
            {"edge": edge, "key": key, "sizes": {",".join(map(str, s)): _encode(v) for s, v in table.items()}}
            for (edge, key), table in self._data.items()
            if keys is None or key in keys
        ]
        rows = [
            [edge, key, ",".join(map(str, probes)), list(row)]
            for (edge, key, probes), row in self.rows.items()
            if keys is None or key in keys
        ]
        return {"format": STORE_FORMAT, "entries": entries, "rows": rows}

    def dumps(self, keys: set[str] | None = None) -> str:
        """The store as compact JSON text."""
        return json.dumps(self.to_json(keys), separators=(",", ":"))

    def merge_json(self, data: Any) -> bool:
        """Add the footprints of `to_json` data; False (and nothing added) when it is not such data."""
        if not isinstance(data, dict) or data.get("format") != STORE_FORMAT:
            return False
        try:
            for e in data["entries"]:
                table = self._data.setdefault((float(e["edge"]), str(e["key"])), {})
                for s, v in e["sizes"].items():
                    table.setdefault(tuple(int(x) for x in s.split(",")), _decode(v))
            for edge, key, probes, row in data.get("rows", []):
                sizes = tuple(int(x) for x in probes.split(","))
                self.rows.setdefault((float(edge), str(key), sizes), tuple(int(v) for v in row))
        except (KeyError, TypeError, ValueError, IndexError, AttributeError):
            return False
        return True


SHARED_FOOTPRINTS = FootprintStore()
