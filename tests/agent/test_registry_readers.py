"""Every registered instruction reader reads the paper's alternating tower (the LLM one from the
STUB server, which answers what a model would).

A reader registered in spg.agent.reader_registry.READERS is run here without a test of its own.
"""

from __future__ import annotations

import json

import pytest

import spg.llm.reading  # noqa: F401  (registers the "llm" reader)
from spg.agent.reader_registry import READERS, ReaderOptions
from spg.agent.reading import Reading
from tests.llm.conftest import stub_llm  # noqa: F401  (the STUB server fixture)

INSTRUCTION = "Construct a tower of 6 blocks using alternating blue and red blocks."
ANSWER = json.dumps(
    {
        "structure": {"concept": "tower", "sizes": [6], "color": None, "shape": None},
        "constraints": [
            {
                "kind": "alternating",
                "args": {
                    "attribute": "color",
                    "values": [{"color": "blue", "shape": None}, {"color": "red", "shape": None}],
                },
            }
        ],
    }
)


@pytest.mark.parametrize("name", READERS.names())
def test_every_reader_reads_the_alternating_tower(name, stub_llm):  # noqa: F811
    stub_llm.answers.append(f"```json\n{ANSWER}\n```")
    reader = READERS.get(name)(ReaderOptions(llm_url=stub_llm.url, llm_model="stub-model"))
    reading = reader(INSTRUCTION)
    assert isinstance(reading, Reading)
    # "a tower of 6 blocks": the size itself, or a total of 6 (the corpus's convention, solved to a size)
    totals = [c for c in reading.constraints if type(c).__name__ == "Total"]
    assert reading.concept == "tower" and (reading.sketch.sizes == (6,) or [t.n for t in totals] == [6])
    others = [c for c in reading.constraints if c not in totals]
    assert len(others) == 1 and "alternat" in type(others[0]).__name__.lower()
