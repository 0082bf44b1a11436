"""Option parsing shared by commands."""
from __future__ import annotations

from spg.core.errors import SpgError

SEARCH_VARIANTS = ("mcts+l+p", "mcts+l-p", "mcts-l+p")


class UsageError(SpgError):
    """A command-line value is malformed."""


def parse_sizes(text: str) -> list[int]:
    """'3,4,5' or '6-10' -> sizes."""
    out: list[int] = []
    for part in text.split(","):
        part = part.strip()
        try:
            if "-" in part:
                a, b = part.split("-", 1)
                out.extend(range(int(a), int(b) + 1))
            elif part:
                out.append(int(part))
        except ValueError:
            raise UsageError(f"--sizes: cannot read {part!r} (expected e.g. 3,4,5 or 6-10)") from None
    if not out or min(out) < 1:
        raise UsageError("--sizes: give positive sizes, e.g. 3,4,5")
    return out


def check_variant(variant: str) -> str:
    """Validate a --search value."""
    v = variant.lower()
    if v not in SEARCH_VARIANTS:
        raise UsageError(f"--search: unknown variant {variant!r} (choose {', '.join(SEARCH_VARIANTS)})")
    return v
