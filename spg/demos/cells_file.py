"""The cells file of `spg demos record`: the placements a person made, in order.

Two forms (README, "Teach by showing")::

    [[0, 0, 0], [1, 0, 0], [1, 0, 1]]
    {"cells": [[0, 0, 0], [1, 0, 0]], "blocks": [4, 7]}

A cell is a lattice offset from the head's start in block edges: x right, y back (away from the
camera), z up. `blocks` names, per step, the scene block that goes there (optional).
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any

from pydantic import BaseModel, ConfigDict, Field, ValidationError

from spg.core.errors import BadInputError
from spg.demos.schema import describe_error

Cell = tuple[int, int, int]


class CellsFileError(BadInputError):
    """A cells file that cannot be read: the message names the file and the field."""

    def __init__(self, path: Path | str, field: str, message: str) -> None:
        self.path, self.field = str(path), field
        super().__init__(f"{path}: {field + ': ' if field else ''}{message}")


class _CellsObject(BaseModel):
    """The object form: cells and, optionally, which block goes to each (a bare list becomes `cells`)."""

    model_config = ConfigDict(strict=True, extra="forbid", frozen=True)

    cells: list[Annotated[list[int], Field(min_length=3, max_length=3)]] = Field(min_length=1)
    blocks: list[int] | None = None


@dataclass(frozen=True)
class Placements:
    """The placements of a hand-made demonstration, in the order they were made.

    cells: lattice offsets from the head's start (block edges; x right, y back, z up).
    blocks: the scene block id of each step, or None to take the first free block that matches
        the instruction's filter.
    """

    cells: tuple[Cell, ...]
    blocks: tuple[int, ...] | None = None


def _field_name(loc: tuple[Any, ...]) -> str:
    """A pydantic location as a field name, with the step it belongs to: cells.2 (step 3)."""
    name = ".".join(str(p) for p in loc)
    if len(loc) >= 2 and loc[0] in ("cells", "blocks") and isinstance(loc[1], int):
        name += f" (step {loc[1] + 1})"
    return name


def parse_cells(data: Any, path: Path | str = "<cells>") -> Placements:
    """Validate already-read JSON; CellsFileError names the field that is wrong."""
    if isinstance(data, list):
        data = {"cells": data}
    elif not isinstance(data, dict):
        raise CellsFileError(
            path, "", 'expected a list of cells [[x, y, z], ...] or {"cells": [...], "blocks": [...]}'
        )
    try:
        model = _CellsObject.model_validate(data)
    except ValidationError as err:
        first = err.errors(include_url=False)[0]
        _, message = describe_error(first)
        if first["type"] in ("too_short", "too_long") and len(first["loc"]) == 2:
            message = "a cell is three integers [x, y, z]"
        if first["type"] == "extra_forbidden":
            message = "unknown field (expected cells and blocks)"
        raise CellsFileError(path, _field_name(first["loc"]), message) from None
    cells = tuple((c[0], c[1], c[2]) for c in model.cells)
    if model.blocks is not None and len(model.blocks) != len(cells):
        raise CellsFileError(
            path, "blocks", f"{len(model.blocks)} block ids for {len(cells)} cells (one per cell)"
        )
    return Placements(cells, tuple(model.blocks) if model.blocks is not None else None)


def load_cells_file(path: Path | str) -> Placements:
    """Read and validate a cells file."""
    path = Path(path)
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except OSError as err:
        raise CellsFileError(path, "", f"cannot read the file ({err.strerror or err})") from None
    except (json.JSONDecodeError, UnicodeDecodeError) as err:
        raise CellsFileError(path, "", f"not valid JSON: {err}") from None
    return parse_cells(data, path)
