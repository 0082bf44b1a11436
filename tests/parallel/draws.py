"""A task whose randomness comes from its item only, in a module that imports numpy alone.

A worker (a Ray worker above all) imports the module of the function it runs; this one costs it
no torch or PyBullet import.
"""

import os

import numpy as np


def draw(seed: int) -> float:
    """One normal draw from the item's own generator."""
    return float(np.random.default_rng(seed).normal())


def env_value(name: str) -> str | None:
    """The worker's value of an environment variable."""
    return os.environ.get(name)


def pid_then_sleep(path: str) -> None:
    """Write this worker's pid to `path`, then sleep far longer than any test waits."""
    import time

    with open(path + ".tmp", "w") as f:
        f.write(str(os.getpid()))
    os.replace(path + ".tmp", path)
    time.sleep(600)


def sleep_then_pid(seconds: float) -> tuple[float, int]:
    """Sleep `seconds`, then return them with this worker's pid (later items can finish first)."""
    import time

    time.sleep(seconds)
    return seconds, os.getpid()


def parent_pid(_item: object) -> int:
    """The pid of the process this worker was forked from."""
    return os.getppid()
