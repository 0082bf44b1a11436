"""The paper's programs as a library, in a dataset's naming (Dataset II: reversed names).

Used as a reference "learned" library: it must score accuracy 1 and IoU 1 (tests, benchmarks).
"""

from __future__ import annotations

import io
import tokenize
from typing import Mapping

from spg.concepts import CURRICULUM, paper_concepts_source
from spg.eval.tasks import dataset_name
from spg.lang.program import program_name
from spg.library import Library, Provenance, add_program


def rename_concepts(source: str, names: Mapping[str, str]) -> str:
    """Program text with concept names (NAME tokens only, never strings) replaced."""
    out: list[str] = []
    starts = [0]
    for line in source.splitlines(keepends=True):
        starts.append(starts[-1] + len(line))
    done = 0
    for tok in tokenize.generate_tokens(io.StringIO(source).readline):
        if tok.type == tokenize.NAME and tok.string in names:
            a = starts[tok.start[0] - 1] + tok.start[1]
            out.append(source[done:a] + names[tok.string])
            done = a + len(tok.string)
    return "".join(out) + source[done:]


def paper_library(dataset: str = "I") -> Library:
    """The paper's 15 programs as a library named as in the dataset (II: tower -> rewot)."""
    mapping = {n: program_name(dataset_name(dataset, n)) for n in CURRICULUM}
    text = rename_concepts(paper_concepts_source(), mapping)
    return add_program(
        Library(),
        text,
        f"paper_concepts[{dataset}]",
        Provenance(origin="paper", notes="the paper's ground-truth program"),
    )


def replaced(library: Library, name: str, source: str) -> Library:
    """The library with one concept's program replaced (e.g. a deliberately wrong one)."""
    return add_program(library, source, f"<{name}>", Provenance(origin="hand-written"))
