"""What a model may answer, as decoding constraints: a GBNF grammar for the one-call Sketch answer
and the token limits that fit each answer (the reader's JSON schema: spg.llm.reading).

The constraints only shape what the sampler can emit; every answer is still validated by the
same code as an unconstrained one (spg.llm.sketch, spg.llm.reading): a constrained answer can
still be wrong, and is refused the same way.
"""

from __future__ import annotations

from spg.llm.client import Decoding
from spg.world.config import COLORS, HELD_OUT_COLORS, SHAPES

# A sketch call is about 20 tokens; a reading about 40-120; a program 30-120 (the paper's longest).
SKETCH_TOKENS = 48
READING_TOKENS = 256
PROGRAM_TOKENS = 160


def _alternatives(words: tuple[str, ...]) -> str:
    return " | ".join(f'"{w}"' for w in words)


def sketch_grammar() -> str:
    """GBNF of `concept(param=N, ..., objects=filter('colour', 'shape'))`, 1-3 sizes, the words we know."""
    return "\n".join(
        [
            'root ::= name "(" size ", " (size ", ")? (size ", ")? "objects=filter(\'" color "\', \'" shape "\'))"',
            "name ::= [a-z] [a-z0-9_]*",
            'size ::= [a-z] [a-z0-9_]* "=" [1-9] [0-9]?',
            "color ::= " + _alternatives(("any", *COLORS, *HELD_OUT_COLORS)),
            "shape ::= " + _alternatives(("any", *SHAPES)),
        ]
    )


SKETCH_DECODING = Decoding(SKETCH_TOKENS, grammar=sketch_grammar())
PROGRAM_DECODING = Decoding(PROGRAM_TOKENS)
