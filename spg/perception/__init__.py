"""Perception: blocks detected from RGB-D keyframes, and the visual grounding of `filter` (paper App.)."""
