"""pybullet without its build banner (the C library writes it to stderr on import, around our progress bars)."""

from __future__ import annotations

import contextlib
import ctypes
import importlib
import os
import sys
from types import ModuleType
from typing import Iterator


@contextlib.contextmanager
def quiet_fds() -> Iterator[None]:
    """Point file descriptors 1 and 2 at /dev/null for the block, draining C stdio buffers first."""
    sys.stdout.flush()
    sys.stderr.flush()
    devnull = os.open(os.devnull, os.O_WRONLY)
    saved = [(fd, os.dup(fd)) for fd in (1, 2)]
    for fd, _ in saved:
        os.dup2(devnull, fd)
    try:
        yield
    finally:
        try:
            ctypes.CDLL(None).fflush(None)
        except (OSError, AttributeError):
            pass
        for fd, copy in saved:
            os.dup2(copy, fd)
            os.close(copy)
        os.close(devnull)


def import_pybullet() -> ModuleType:
    """The pybullet module (imported quietly)."""
    if "pybullet" in sys.modules:
        return sys.modules["pybullet"]
    with quiet_fds():
        return importlib.import_module("pybullet")


def connect_direct(pb: ModuleType) -> int:
    """A new DIRECT-mode physics client, without the banner."""
    with quiet_fds():
        return pb.connect(pb.DIRECT)
