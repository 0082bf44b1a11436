"""`spg do`'s instruction reading through an LLM: the model answers JSON data, our validators type it.

The model is asked for ``{"structure": {"concept", "sizes", "color", "shape"}, "constraints":
[{"kind", "args"}, ...]}`` — the constraint shape RESULT.json writes. The few-shot examples are
produced by our own grammar reader, so they always match the schema. The answer is parsed as JSON
(never evaluated), validated field by field by pydantic (spg.agent.constraint_json: an unknown
constraint kind, a missing or extra field, a wrong type is refused, naming the field), and checked
like every reading (known colours, a size). A refused answer is a BadInputError (exit 2): nothing
moves and no RESULT.json is written.

Importing this module registers the reader `llm` in spg.agent.reader_registry.READERS.
"""

from __future__ import annotations

import json
from typing import Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from spg.agent.constraint_json import (
    KIND_NAMES,
    ConstraintData,
    ShapeName,
    constraints_from_json,
    validation_message,
)
from spg.agent.reader_registry import READERS, Reader, ReaderOptions
from spg.agent.reading import Reading, checked_reading, read_instruction
from spg.core.errors import BadInputError
from spg.llm.answers import code_of
from spg.llm.client import ChatClient, Decoding, LLMConfig
from spg.llm.grammars import READING_TOKENS
from spg.sketch.types import ANY, Sketch

EXAMPLES = (
    "build a tower of size 4 using red cubes such that no block has the same color as the block on top of it",
    "construct a row of size 5 using alternating blue and yellow blocks",
    "make a staircase of size 3 where exactly 2 blocks are blue and the rest red",
    "build a tower of green dice as tall as the existing tower of white dice",
    "build a row of total 6 blocks such that no green block is next to a blue or yellow block",
)


class LLMReadingError(BadInputError):
    """The LLM's reading of an instruction was refused (exit 2); the message names the field."""


class StructureData(BaseModel):
    """The build part: concept name (snake_case), sizes (may be empty with a total/same_size), filter."""

    model_config = ConfigDict(extra="forbid", frozen=True, strict=True)
    concept: str = Field(pattern=r"^[a-z][a-z0-9_]*$")
    sizes: list[int] = Field(default_factory=list, max_length=3)
    color: str | None = None
    shape: ShapeName | None = None


class ReadingData(BaseModel):
    """The whole answer (constraints are typed separately, by spg.agent.constraint_json)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    structure: StructureData
    constraints: list[object] = Field(default_factory=list)


class _ReadingSchema(BaseModel):
    """The whole answer with every constraint typed: only for the JSON schema of constrained decoding."""

    model_config = ConfigDict(extra="forbid")
    structure: StructureData
    constraints: list[ConstraintData] = Field(max_length=6)


def reading_schema() -> dict[str, Any]:
    """JSON schema of the reader's answer (what `parse_reading` validates; sent when decoding is constrained)."""
    return _ReadingSchema.model_json_schema()


READING_DECODING = Decoding(READING_TOKENS, json_schema=reading_schema(), stop=("\nInstruction",))


def reading_json(reading: Reading) -> dict[str, object]:
    """A Reading in the answer's JSON shape (the examples of the prompt)."""
    s = reading.sketch
    return {
        "structure": {
            "concept": s.concept,
            "sizes": list(s.sizes),
            "color": None if s.color == ANY else s.color,
            "shape": None if s.shape == ANY else s.shape,
        },
        "constraints": [{"kind": c.kind, "args": c.args()} for c in reading.constraints],
    }


# The prompt's fixed text (data: the words a model reads; the tests check what the parser relies on).
SYSTEM_PROMPT = "You read instructions into JSON. Answer with JSON only."
PROMPT_HEAD = (
    "Read a block-building instruction into JSON. Answer with the JSON object only:",
    '{"structure": {"concept": <snake_case name>, "sizes": [<int>...], "color": <colour or null>, '
    '"shape": "cube" | "dice" | "lego" | null}, "constraints": [{"kind": <kind>, "args": {...}}, ...]}',
    "Constraint kinds: " + ", ".join(KIND_NAMES) + ".",
    'A block kind is {"color": <colour or null>, "shape": <shape or null>}; directions are left, '
    "right, front, back, top, below.",
)


def reading_messages(instruction: str) -> list[dict[str, str]]:
    """The prompt: the JSON shape, the constraint kinds, examples read by our grammar, the task."""
    lines = [*PROMPT_HEAD, ""]
    for text in EXAMPLES:
        lines += [f"Instruction: {text}", json.dumps(reading_json(read_instruction(text)))]
    lines += ["", f"Instruction: {instruction}"]
    return [{"role": "system", "content": SYSTEM_PROMPT}, {"role": "user", "content": "\n".join(lines)}]


def parse_reading(answer: str, instruction: str, model: str = "") -> Reading:
    """The Reading of the model's `answer` (JSON data); LLMReadingError names what was wrong."""
    head = f'the LLM\'s reading of "{instruction.strip()}" was refused'
    raw = code_of(answer)
    try:
        data = json.loads(raw)
    except ValueError:
        raise LLMReadingError(f"{head}: the answer is not JSON: {raw[:120]!r}") from None
    try:
        parsed = ReadingData.model_validate(data)
    except ValidationError as err:
        raise LLMReadingError(f"{head}: {validation_message(err)}") from None
    st = parsed.structure
    if any(n < 1 for n in st.sizes):
        raise LLMReadingError(f"{head}: field structure.sizes: sizes must be 1 or more, got {st.sizes}")
    sketch = Sketch(st.concept, tuple(st.sizes), st.color or ANY, st.shape or ANY)
    try:
        constraints = constraints_from_json(parsed.constraints)
        return checked_reading(instruction, sketch, constraints, "llm", model)
    except BadInputError as err:
        raise LLMReadingError(f"{head}: {err}") from None


def llm_read(client: ChatClient, instruction: str) -> Reading:
    """Ask the model to read `instruction`; the answer is validated by `parse_reading`."""
    answer = client.complete(reading_messages(instruction), READING_DECODING)
    return parse_reading(answer, instruction, client.config.model)


@READERS.register("llm")
def llm_reader(options: ReaderOptions) -> Reader:
    """The LLM reader (needs --llm-url and --llm-model; the key from $SPG_LLM_API_KEY)."""
    if not options.llm_url or not options.llm_model:
        raise LLMReadingError("the LLM reader needs --llm-url URL and --llm-model NAME")
    client = ChatClient(LLMConfig(options.llm_url, options.llm_model))
    return lambda text: llm_read(client, text)
