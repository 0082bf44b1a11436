"""Errors of the program language: one line each, with the line number where there is one."""

from __future__ import annotations

from spg.core.errors import SpgError


class ProgramError(SpgError):
    """A program is outside the SPG language (raised while parsing and validating)."""

    def __init__(self, message: str, line: int | None = None, source: str = "<program>") -> None:
        self.message, self.line, self.source = message, line, source
        where = f"{source}, line {line}" if line is not None else source
        super().__init__(f"{where}: {message}")


class ExecutionError(SpgError):
    """Running a valid program failed (step limit, empty object set, bad argument ...)."""

    def __init__(self, message: str, line: int | None = None) -> None:
        self.message, self.line = message, line
        super().__init__(f"line {line}: {message}" if line is not None else message)
