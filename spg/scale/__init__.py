"""Cost curves: evaluation time against workers, learning time against library and demonstration size."""

from spg.scale.curves import (
    CostCurves,
    CurvesConfig,
    DemoSizePoint,
    EvalPoint,
    LibraryPoint,
    demos_of,
    library_of,
    measure,
    synthetic_program,
)
from spg.scale.plot import plot_curves
from spg.scale.report import cost_curves_section

__all__ = [
    "CostCurves",
    "CurvesConfig",
    "DemoSizePoint",
    "EvalPoint",
    "LibraryPoint",
    "cost_curves_section",
    "demos_of",
    "library_of",
    "measure",
    "plot_curves",
    "synthetic_program",
]
