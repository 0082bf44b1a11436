"""Consoles for the CLI: lines are never hard-wrapped, so errors stay one line in logs.

Rich reads `[word]` in a printed string as markup and drops it, so "pip install 'spg[ray]'"
would print as "pip install 'spg'". These consoles have markup off: every string prints as it
is (messages, names, paths, values), and a styled line is built by `styled` from plain pieces
and (text, style) pieces, none of which is read as markup.
"""

from rich.console import Console
from rich.text import Text


def stdout_console() -> Console:
    """Console on stdout."""
    return Console(soft_wrap=True, markup=False)


def stderr_console() -> Console:
    """Console on stderr."""
    return Console(stderr=True, soft_wrap=True, markup=False)


def styled(*parts: str | Text | tuple[str, str]) -> Text:
    """One line of plain strings, Texts and (text, style) pairs; no piece is read as markup."""
    return Text.assemble(*parts)
