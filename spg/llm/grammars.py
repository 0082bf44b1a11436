"""What a model may answer, as decoding constraints: a GBNF grammar for the one-call Sketch answer
and the token limits that fit each answer (the reader's JSON schema: spg.llm.reading).

The constraints only shape what the sampler can emit; every answer is still validated by the
same code as an unconstrained one (spg.llm.sketch, spg.llm.reading): a constrained answer can
still be wrong, and is refused the same way.
"""

from __future__ import annotations

from spg.llm.client import Decoding
from spg.world.config import COLORS, HELD_OUT_COLORS, SHAPES

# A sketch call is about 20 tokens (40 with the comment line a pretrained model writes first); a reading
# about 40-120; a program 30-120 (the paper's longest).
SKETCH_TOKENS = 64
READING_TOKENS = 256
PROGRAM_TOKENS = 160


def _alternatives(words: tuple[str, ...]) -> str:
    return " | ".join(f'"{w}"' for w in words)


def sketch_grammar() -> str:
    """GBNF of `concept(param=N, ..., objects=filter('colour', 'shape'))`, 1-3 sizes, the words we know,
    after at most one comment line (the prompt's examples are `# instruction: …` lines, each followed
    by its call: a pretrained model writes the comment first, and spg.llm.sketch skips it)."""
    return "\n".join(
        [
            'root ::= ("#" [^\\n]* "\\n")? call',
            'call ::= name "(" size ", " (size ", ")? (size ", ")? "objects=filter(\'" color "\', \'" shape "\'))"',
            "name ::= [a-z] [a-z0-9_]*",
            'size ::= [a-z] [a-z0-9_]* "=" [1-9] [0-9]?',
            "color ::= " + _alternatives(("any", *COLORS, *HELD_OUT_COLORS)),
            "shape ::= " + _alternatives(("any", *SHAPES)),
        ]
    )


# Where the few-shot prompts' next example would begin (spg.llm.prompts): an answer ends there, so a
# model that runs on into another example (a pretrained one does) is cut after its own answer.
SKETCH_STOP = ("\n#",)
PROGRAM_STOP = ("\nCurrent task", "\nExample task", "\n# Function Call")

SKETCH_DECODING = Decoding(SKETCH_TOKENS, grammar=sketch_grammar(), stop=SKETCH_STOP)
PROGRAM_DECODING = Decoding(PROGRAM_TOKENS, stop=PROGRAM_STOP)
