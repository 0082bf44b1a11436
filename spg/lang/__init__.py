"""The SPG program language: parsing, validation and interpretation."""

from spg.lang.errors import ExecutionError, ProgramError
from spg.lang.interpreter import Interpreter, InterpreterConfig
from spg.lang.primitives import ObjSet
from spg.lang.program import CallExpr, ConceptDef, parse_call, parse_program

__all__ = [
    "CallExpr",
    "ConceptDef",
    "ExecutionError",
    "Interpreter",
    "InterpreterConfig",
    "ObjSet",
    "ProgramError",
    "parse_call",
    "parse_program",
]
