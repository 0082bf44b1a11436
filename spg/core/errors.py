"""The base of every error a user can cause: the CLI prints its message, never a traceback."""


class SpgError(Exception):
    """An error with a message meant for the user (bad file, unknown concept, impossible request).

    `exit_code` is the process exit status the CLI uses for it (docs/design.md, "Exit codes"):
    1 by default; 2 bad input; 3 unknown concept without demonstrations; 4 cannot be done.
    """

    exit_code: int = 1


class BadInputError(SpgError, ValueError):
    """A malformed file, flag or instruction (exit 2)."""

    exit_code = 2


class UnknownConceptError(SpgError):
    """An instruction names a concept the library lacks and no demonstrations were given (exit 3)."""

    exit_code = 3


class CannotBeDoneError(SpgError):
    """A well-formed request that cannot be carried out: unsatisfiable, too few blocks, no plan (exit 4)."""

    exit_code = 4
