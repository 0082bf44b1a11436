"""The `spg` command: one clear message and a non-zero exit on any user error, never a traceback."""

from __future__ import annotations

import os
import sys


def __getattr__(name: str) -> object:
    """`app` (the typer application) imported when first asked for: `spg --help` never needs it."""
    if name == "app":
        from spg.cli.app import app

        globals()["app"] = app
        return app
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")


def _register() -> None:
    """Attach the command modules (each is one small file; only the one asked for when known)."""
    from spg.cli.lazy_commands import register_for

    register_for(sys.argv[1:2])


def run() -> None:
    """Entry point of the `spg` executable."""
    if sys.argv[1:] == ["--help"]:  # the command index only: no typer, no command module
        from spg.cli.top_help import print_top_help

        print_top_help()
        sys.exit(0)
    import typer

    from spg.cli.console import stderr_console, styled

    err = stderr_console()
    _register()
    try:
        rc = sys.modules[__name__].app(standalone_mode=False)
    except typer.Abort:
        err.print(styled(("aborted", "red")))
        sys.exit(130)
    except typer.Exit as exc:
        sys.exit(exc.exit_code)
    except typer.TyperException as exc:
        show = getattr(exc, "show", None)
        if callable(show):
            show()
        else:
            err.print(styled(("error:", "red"), f" {exc.format_message()}"))
        sys.exit(exc.exit_code)
    except KeyboardInterrupt:
        err.print(styled(("interrupted", "red")))
        sys.exit(130)
    except Exception as exc:  # the CLI contract: a message, not a traceback
        if os.environ.get("SPG_DEBUG"):
            raise
        from spg.core.errors import SpgError

        if isinstance(exc, (SpgError, ValueError, OSError)):
            err.print(styled(("error:", "red"), f" {exc}"), highlight=False)
            sys.exit(exc.exit_code if isinstance(exc, SpgError) else 1)
        err.print(styled((f"internal error ({type(exc).__name__}):", "red"), f" {exc}"), highlight=False)
        sys.exit(70)  # EX_SOFTWARE: a bug of ours, not the user's input
    sys.exit(rc if isinstance(rc, int) else 0)
