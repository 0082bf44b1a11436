"""The replay tests run the real `spg` entry point too (fixture shared with tests/cli)."""

from tests.cli.conftest import spg  # noqa: F401
