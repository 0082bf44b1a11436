"""Perception models by name: the block detectors and the grounding networks (the seam for new ones).

Everything that perceives goes through these registries: `perceive_frame` (and so the images-only
demonstration reader, the grounded `filter` of `spg eval --perception`, `spg do --perceive`) finds
its detector in DETECTORS, and the commands, the evaluation's workers and the demo reader
(spg.perception.loaders) find the grounding network in GROUNDERS. Importing this module imports
neither torch nor scipy; an entry imports its implementation when called.

A detector reads a depth image (metres along the view axis) seen by a camera, with the block edge
in metres and the detector's tuning, and returns the blocks it sees. A grounding network entry
loads the network of a folder (an error naming the file when it is missing) or makes sure there
is one (training and saving it when missing). docs/extending.md, "A perception model".
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable

from spg.core.registry import Registry

if TYPE_CHECKING:
    import numpy as np

    from spg.perception.detect import Detection, DetectorConfig
    from spg.perception.grounding_net import Grounder
    from spg.world.config import CameraConfig

Log = Callable[[str], None]
Detector = Callable[["np.ndarray", "CameraConfig", float, "DetectorConfig"], "tuple[Detection, ...]"]

DETECTORS: Registry[Detector] = Registry("block detector")
DEFAULT_DETECTOR = "lattice-votes"


@DETECTORS.register(DEFAULT_DETECTOR)
def lattice_votes(
    depth: np.ndarray, camera: CameraConfig, edge: float, config: DetectorConfig
) -> tuple[Detection, ...]:
    """Surface normals vote for block centres on the lattice (spg.perception.detect.detect_blocks)."""
    from spg.perception.detect import detect_blocks

    return detect_blocks(depth, camera, edge, config)


@dataclass(frozen=True)
class GroundingModel:
    """A grounding network kind: a description, how to load a folder's network, how to make sure
    a folder has one (load it, or train and save it when missing)."""

    description: str
    load: Callable[[Path], Grounder]
    ensure: Callable[[Path, Log], Grounder]


def _load_cnn(directory: Path) -> Grounder:
    """The folder's CNN checkpoint (GroundingCheckpointError naming the file when missing)."""
    from spg.perception.grounding_train import CHECKPOINT_FILE, load_grounder

    return load_grounder(directory / CHECKPOINT_FILE)


def _ensure_cnn(directory: Path, log: Log) -> Grounder:
    """The folder's CNN, trained on renders and saved first when missing (~3 min)."""
    from spg.perception.grounding_train import ensure_grounder

    return ensure_grounder(directory, log)


GROUNDERS: Registry[GroundingModel] = Registry("grounding network")
DEFAULT_GROUNDER = "cnn"
GROUNDERS.register(
    DEFAULT_GROUNDER,
    GroundingModel("a crop CNN: P(colour) and P(shape) of each detected block", _load_cnn, _ensure_cnn),
)
