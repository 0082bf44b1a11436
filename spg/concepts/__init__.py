"""The paper's ground-truth concepts, shipped as SPG program text, and the curriculum order."""

from __future__ import annotations

from importlib import resources

from spg.lang.program import ConceptDef, parse_program

SIMPLE_CONCEPTS: tuple[str, ...] = (
    "row",
    "column",
    "tower",
    "inverted_row",
    "inverted_column",
    "diagonal_45",
    "diagonal_135",
    "diagonal_225",
    "diagonal_315",
)
COMPLEX_CONCEPTS: tuple[str, ...] = (
    "staircase",
    "inverted_staircase",
    "pyramid",
    "arch_bridge",
    "boundary",
    "x",
)
CURRICULUM: tuple[str, ...] = SIMPLE_CONCEPTS + COMPLEX_CONCEPTS


def paper_concepts_source() -> str:
    """The program text of the paper's 15 concepts."""
    return resources.files("spg.concepts").joinpath("paper_concepts.spg").read_text()


def paper_concepts() -> dict[str, ConceptDef]:
    """The paper's 15 concepts, parsed and validated, by name."""
    defs = parse_program(paper_concepts_source(), source="paper_concepts.spg")
    return {d.name: d for d in defs}


def reversed_name(name: str) -> str:
    """Dataset II's name for a concept: its letters reversed (tower -> rewot)."""
    return name[::-1]
