"""Defaults shared by the perception stages and the commands that start them (no heavy imports)."""

from __future__ import annotations

GROUNDING_SCENES = 450
"""Rendered scenes the grounding network trains on: by `spg pretrain` and by any command that
finds no grounding checkpoint (about 19 crops each, 35 % of them loose blocks only; about 3 minutes)."""
