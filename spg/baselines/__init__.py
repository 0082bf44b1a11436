"""Baselines measured beside SPG: the paper's purely neural StructDiffusion rows (SD, SD+G).

`spg baseline train --kind neural` trains the model (spg.baselines.train); `spg eval --baseline`
scores it on the same test tasks (spg.baselines.evaluate). Kept free of torch at import time.
"""

from spg.baselines.registry import BASELINE_KINDS, VARIANTS

__all__ = ["BASELINE_KINDS", "VARIANTS"]
