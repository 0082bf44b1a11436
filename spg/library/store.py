"""The concept library: validated program text + signature + provenance, persisted atomically."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field, replace
from datetime import UTC, datetime
from pathlib import Path
from typing import Iterable, Literal

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from spg.core.errors import SpgError
from spg.core.files import write_text_atomic
from spg.lang.errors import ProgramError
from spg.lang.program import ConceptDef, parse_program

LIBRARY_FORMAT: Literal["spg-library/1"] = "spg-library/1"


class LibraryError(SpgError):
    """A library file is missing, malformed, or holds an invalid program."""


class ProvenanceModel(BaseModel):
    """Where a concept came from."""

    model_config = ConfigDict(extra="forbid")
    origin: Literal["learned", "hand-written", "paper"] = "hand-written"
    demos: list[str] = Field(default_factory=list)
    plan: str = ""
    score: float | None = None
    search: str = ""
    created: str = ""
    notes: str = ""
    demo_scores: list[float] = Field(default_factory=list)
    outliers: list[str] = Field(default_factory=list)
    unseen: list[str] = Field(default_factory=list)
    proposer: str = ""
    sketcher: str = ""
    llm_model: str = ""


class ConceptModel(BaseModel):
    """One stored concept."""

    model_config = ConfigDict(extra="forbid")
    name: str
    params: list[str]
    source: str
    provenance: ProvenanceModel = Field(default_factory=ProvenanceModel)


class LibraryModel(BaseModel):
    """The library file."""

    model_config = ConfigDict(extra="forbid")
    format: Literal["spg-library/1"] = LIBRARY_FORMAT
    concepts: list[ConceptModel] = Field(default_factory=list)


@dataclass(frozen=True)
class Provenance:
    """Where a concept came from: demonstrations, chosen plan, verification score.

    `demo_scores`: the verification score per demonstration (same order as `demos`);
    `outliers`: the demonstrations allowed to disagree (`--allow-outliers`), by file path;
    `unseen`: what the program builds at sizes no demonstration showed (the guard's runs).
    `proposer`: what proposed the program (a PROPOSERS name: "symbolic", "llm", "llm-scene-graph");
    `sketcher`: what read the instructions into signatures ("grammar" or "llm"); `llm_model`:
    the model's name when an LLM took part.
    Libraries written before these fields existed load with them empty.
    """

    origin: str = "hand-written"
    demos: tuple[str, ...] = ()
    plan: str = ""
    score: float | None = None
    search: str = ""
    created: str = ""
    notes: str = ""
    demo_scores: tuple[float, ...] = ()
    outliers: tuple[str, ...] = ()
    unseen: tuple[str, ...] = ()
    proposer: str = ""
    sketcher: str = ""
    llm_model: str = ""


@dataclass(frozen=True)
class LibraryEntry:
    """A concept in the library."""

    concept: ConceptDef
    provenance: Provenance = field(default_factory=Provenance)

    @property
    def name(self) -> str:
        """The concept's name."""
        return self.concept.name


@dataclass(frozen=True)
class Library:
    """An ordered set of concepts; later concepts may call earlier ones."""

    entries: tuple[LibraryEntry, ...] = ()

    @property
    def names(self) -> tuple[str, ...]:
        """Concept names in library order."""
        return tuple(e.name for e in self.entries)

    def concepts(self) -> dict[str, ConceptDef]:
        """Concepts by name (what the interpreter and planner take)."""
        return {e.name: e.concept for e in self.entries}

    def get(self, name: str) -> LibraryEntry:
        """The entry of one concept, or LibraryError naming what exists."""
        for e in self.entries:
            if e.name == name:
                return e
        raise LibraryError(
            f"no concept {name!r} in the library (it has: {', '.join(self.names) or 'nothing'})"
        )

    def with_entry(self, entry: LibraryEntry) -> Library:
        """A library with this entry added, replacing a concept of the same name in place."""
        return self.with_entries((entry,))

    def with_entries(self, entries: Iterable[LibraryEntry]) -> Library:
        """A library with these entries added in order, each replacing a concept of its name in place.

        One pass over the library, whatever the number of entries (adding 10 000 concepts one
        `with_entry` at a time would copy the library 10 000 times).
        """
        merged = {e.name: e for e in self.entries}
        for entry in entries:
            merged[entry.name] = entry  # a new name goes last; a known one keeps its place
        return Library(tuple(merged.values()))

    def restricted(self, names: Iterable[str]) -> Library:
        """Only the named concepts (and in library order)."""
        keep = set(names)
        return Library(tuple(e for e in self.entries if e.name in keep))


def now_iso() -> str:
    """Current UTC time, ISO-8601, seconds."""
    return datetime.now(UTC).replace(microsecond=0).isoformat()


def entries_from_source(
    text: str, source: str, known: Iterable[str] = (), provenance: Provenance = Provenance()
) -> tuple[LibraryEntry, ...]:
    """Validate a program text and wrap each concept as a library entry."""
    from spg.plan.footprints import collector_paused

    with collector_paused():
        defs = parse_program(text, source=source, known_concepts=known)
        return tuple(LibraryEntry(d, provenance) for d in defs)


def add_program(library: Library, text: str, source: str, provenance: Provenance = Provenance()) -> Library:
    """Add (or replace) the concepts of a program text, validated against the library."""
    return library.with_entries(entries_from_source(text, source, frozenset(library.names), provenance))


_WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def _parse_concepts(p: Path, concepts: list[ConceptModel]) -> list[ConceptDef]:
    """Each stored concept's source parsed and validated against the library's names, in order.

    A concept is validated against the library's names that occur in its own text (a call of
    any other name cannot be in it): the same verdict as against all of them, without building
    a set of 10 000 names for each of 10 000 concepts.
    """
    from spg.plan.footprints import collector_paused

    with collector_paused():
        return _parse_each(p, concepts, frozenset(c.name for c in concepts))


def _parse_each(p: Path, concepts: list[ConceptModel], names: frozenset[str]) -> list[ConceptDef]:
    """The concepts parsed one by one (see `_parse_concepts`)."""
    out = []
    for i, c in enumerate(concepts):
        known = names.intersection(_WORD.findall(c.source))
        try:
            one = parse_program(c.source, source=f"{p}: concepts.{i} ({c.name})", known_concepts=known)
        except ProgramError as err:
            raise LibraryError(str(err)) from None
        if len(one) != 1 or one[0].name != c.name:
            raise LibraryError(f"{p}: field concepts.{i}.source must define exactly the concept {c.name!r}")
        out.append(one[0])
    return out


def load_library(path: str | Path, missing_ok: bool = False) -> Library:
    """Read and validate a library file; parses program text, never executes it."""
    p = Path(path)
    if not p.exists():
        if missing_ok:
            return Library()
        raise LibraryError(f"{p}: no such library file")
    try:
        raw = json.loads(p.read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise LibraryError(f"{p}: not a readable JSON library file ({err})") from None
    try:
        model = LibraryModel.model_validate(raw)
    except ValidationError as err:
        first = err.errors()[0]
        where = ".".join(str(x) for x in first["loc"]) or "(top level)"
        raise LibraryError(f"{p}: field {where}: {first['msg']}") from None
    entries: list[LibraryEntry] = []
    for c, concept in zip(model.concepts, _parse_concepts(p, model.concepts)):
        raw_prov = c.provenance
        prov = Provenance(
            **{
                **raw_prov.model_dump(),
                "demos": tuple(raw_prov.demos),
                "demo_scores": tuple(raw_prov.demo_scores),
                "outliers": tuple(raw_prov.outliers),
                "unseen": tuple(raw_prov.unseen),
            }
        )
        entries.append(LibraryEntry(concept, prov))
    _read_index(p)
    library = Library().with_entries(entries)
    from spg.plan.footprints import collector_paused, concept_keys

    with collector_paused():
        concept_keys(library.concepts())  # the keys its index is looked up by, remembered
    return library


def library_model(library: Library) -> LibraryModel:
    """The pydantic model of a library (what is written to disk)."""
    return LibraryModel(
        concepts=[
            ConceptModel(
                name=e.name,
                params=list(e.concept.params),
                source=e.concept.source,
                provenance=ProvenanceModel(
                    **{
                        **e.provenance.__dict__,
                        "demos": list(e.provenance.demos),
                        "demo_scores": list(e.provenance.demo_scores),
                        "outliers": list(e.provenance.outliers),
                        "unseen": list(e.provenance.unseen),
                    }
                ),
            )
            for e in library.entries
        ]
    )


def footprints_path(path: str | Path) -> Path:
    """The library's index beside it: `lib.json` -> `lib.json.footprints` (spg.plan.footprints)."""
    p = Path(path)
    return p.with_name(p.name + ".footprints")


def save_library(library: Library, path: str | Path, index: bool = True) -> None:
    """Write the library atomically: a temp file in the same folder, fsync, then rename.

    With `index`, the library's index is written beside it (`footprints_path`): every macro's
    footprints at the probe sizes (and those computed so far at other sizes), keyed by content,
    so the next run's relevance test is a lookup. Only concepts new since the last save are
    executed; the index is a cache (a missing or stale one costs time, never results).
    """
    write_text_atomic(path, library_model(library).model_dump_json(indent=2))
    if index:
        from spg.plan.footprints import SHARED_FOOTPRINTS
        from spg.plan.library_index import LibraryIndex
        from spg.plan.macros import MacroTable
        from spg.world.config import WorldConfig

        table = MacroTable(library.concepts(), WorldConfig().edge, store=SHARED_FOOTPRINTS)
        LibraryIndex.of(table)
        keys = {table.key(n) for n in library.names}
        write_text_atomic(footprints_path(path), SHARED_FOOTPRINTS.dumps(keys))


def _read_index(path: Path) -> None:
    """Add the footprints saved beside a library to this process's store (ignored when unreadable)."""
    from spg.plan.footprints import SHARED_FOOTPRINTS

    side = footprints_path(path)
    if not side.exists():
        return
    try:
        SHARED_FOOTPRINTS.merge_json(json.loads(side.read_text()))
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return


def with_provenance(entry: LibraryEntry, **changes: object) -> LibraryEntry:
    """A copy of an entry with some provenance fields changed."""
    return LibraryEntry(entry.concept, replace(entry.provenance, **changes))  # type: ignore[arg-type]  # replace() rejects unknown field names at run time
