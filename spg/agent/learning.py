"""Asking for demonstrations: learn the concepts an instruction lacks, exactly as `spg learn` does."""

from __future__ import annotations

from pathlib import Path
from typing import Callable, Sequence

from spg.demos.schema import load_demonstration
from spg.ground.demonstration import Demonstration
from spg.lang.program import program_name
from spg.library import Library, save_library
from spg.library.learner import LearnConfig, find_demo_files, learn_concept, sketches_of


def learn_missing(
    missing: Sequence[str],
    demo_dirs: Sequence[Path],
    library: Library,
    library_path: Path,
    config: LearnConfig,
    log: Callable[[str], None] = lambda _m: None,
    read: Callable[[Path], Demonstration] = load_demonstration,
) -> tuple[Library, list[str]]:
    """Learn every missing concept that one of the demonstration folders teaches.

    Each folder holds demonstrations of one concept; each concept learned is stored in the library
    file atomically before the next. Returns the library and the concepts still missing.
    read: how a demonstration file is read (images-only ones through perception: spg.perception.loaders).
    """
    still = list(missing)
    for folder in demo_dirs:
        files = find_demo_files([folder])
        demos = [read(f) for f in files]
        sources = [str(f) for f in files]
        name = program_name(sketches_of(demos, sources)[0].concept)
        if name not in still:
            log(f"{folder}: teaches {name!r}, which the instruction does not need; skipped")
            continue
        outcome = learn_concept(demos, library, config, sources=sources)
        library = library.with_entry(outcome.entry)
        save_library(library, library_path)
        still.remove(name)
        log(
            f"learned {name} from {len(demos)} demonstration(s) in {outcome.seconds:.1f} s "
            f"(score {outcome.score:.3f}) -> {library_path}"
        )
    return library, still
