"""The base of every error a user can cause: the CLI prints its message, never a traceback."""


class SpgError(Exception):
    """An error with a message meant for the user (bad file, unknown concept, impossible request)."""
