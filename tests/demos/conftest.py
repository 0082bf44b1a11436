"""Shared fixtures of the demonstration tests."""

from __future__ import annotations

from pathlib import Path
from typing import Iterator

import pytest

from spg.concepts import paper_concepts
from spg.demos.generate import generate_demonstration
from spg.ground.demonstration import Demonstration, TaskSpec
from spg.lang import ConceptDef
from spg.world.tabletop import TabletopEnv


@pytest.fixture(scope="session")
def concepts() -> dict[str, ConceptDef]:
    """The paper's concepts."""
    return paper_concepts()


@pytest.fixture(scope="module")
def env() -> Iterator[TabletopEnv]:
    """One tabletop reused by a module's tests."""
    with TabletopEnv() as e:
        yield e


@pytest.fixture(scope="module")
def rendered_demo(tmp_path_factory: pytest.TempPathFactory, concepts, env) -> tuple[Demonstration, Path]:
    """A rendered staircase(2) demonstration written to disk, and its folder."""
    folder = tmp_path_factory.mktemp("demo")
    demo = generate_demonstration(
        concepts, TaskSpec("staircase", (2,), "green", "dice"), 11, n_distractors=4, image_dir=folder, env=env
    )
    return demo, folder
