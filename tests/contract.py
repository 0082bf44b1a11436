"""The RESULT.json keys of the CLI contract (docs/design.md, "RESULT.json"), written out by hand.

Tests compare what the code writes against these, never against a constant of the code itself.
"""

EXECUTE_KEYS = {
    "call",
    "seed",
    "edge",
    "start_head",
    "error",
    "all_supported",
    "initial_scene",
    "final_scene",
    "actions",
    "placements",
}
DO_KEYS = {"instruction", "understood", "constraints", "assignment", "checks", "moves"}
