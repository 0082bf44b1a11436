"""Consoles for the CLI: lines are never hard-wrapped, so errors stay one line in logs."""

from rich.console import Console


def stdout_console() -> Console:
    """Console on stdout."""
    return Console(soft_wrap=True)


def stderr_console() -> Console:
    """Console on stderr."""
    return Console(stderr=True, soft_wrap=True)
