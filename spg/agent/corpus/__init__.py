"""The paraphrase corpus of `spg do`'s reader: instructions and their expected readings (README.md)."""

from __future__ import annotations

import json
from importlib import resources

from spg.agent.corpus.entries import Json

PARTS: tuple[str, ...] = (
    "dev",
    "heldout1",
    "heldout2",
    "heldout3",
    "heldout4",
    "heldout5",
    "heldout6",
    "refuse",
)


def load_part(part: str) -> list[Json]:
    """The entries of one part (dev, heldout1, ..., heldout4, refuse), as stored in spg/agent/corpus/PART.jsonl."""
    text = resources.files("spg.agent.corpus").joinpath(f"{part}.jsonl").read_text()
    return [json.loads(line) for line in text.splitlines() if line.strip()]
