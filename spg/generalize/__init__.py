"""Generalize: plans of a few demonstrations -> one verified, inductive program.

Paper §4 "(Generalize)"; docs/design.md, "Sketch → Plan → Generalize".
"""

from spg.generalize.accuracy import AccuracyReport, SizeCheck, program_accuracy
from spg.generalize.generalize import GeneralizeResult, VerifiedProgram, generalize, robust_score, verify
from spg.generalize.proposer import Candidate, DemoPlans, Proposer, SymbolicProposer
from spg.generalize.tracing import cells_plan, macro_plan, placed_cells
from spg.generalize.verify import DemoScore, VerifyConfig

__all__ = [
    "AccuracyReport",
    "Candidate",
    "DemoPlans",
    "DemoScore",
    "GeneralizeResult",
    "Proposer",
    "SizeCheck",
    "SymbolicProposer",
    "VerifiedProgram",
    "VerifyConfig",
    "cells_plan",
    "generalize",
    "macro_plan",
    "placed_cells",
    "program_accuracy",
    "robust_score",
    "verify",
]
