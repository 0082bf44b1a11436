"""Registries: baseline kinds (the choices of `spg baseline train --kind`) and evaluated variants.

Kept free of torch: the CLI reads the choices at start-up; a kind's trainer and loader import
their module (and torch) only when called.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING, Callable, Sequence

from spg.core.registry import Registry

if TYPE_CHECKING:
    from spg.baselines.checkpoint import NeuralBaseline
    from spg.baselines.train import TrainConfig
    from spg.ground.demonstration import Demonstration

Log = Callable[[str], None]


@dataclass(frozen=True)
class BaselineKind:
    """A trainable baseline: a one-line description, its trainer and its loader."""

    description: str
    train: Callable[[Sequence[Demonstration], TrainConfig, str, Log, Sequence[str]], NeuralBaseline]
    load: Callable[[str | Path], NeuralBaseline]


def _train_neural(
    demos: Sequence[Demonstration], config: TrainConfig, kind: str, log: Log, sources: Sequence[str]
) -> NeuralBaseline:
    """Train the StructDiffusion-style model (imports torch on first use)."""
    from spg.baselines.train import train_baseline

    return train_baseline(demos, config, kind, log, sources)


def _train_regression(
    demos: Sequence[Demonstration], config: TrainConfig, kind: str, log: Log, sources: Sequence[str]
) -> NeuralBaseline:
    """The same transformer regressing the targets directly (no diffusion; one answer per scene)."""
    import dataclasses

    from spg.baselines.train import train_baseline

    return train_baseline(demos, dataclasses.replace(config, objective="regression"), kind, log, sources)


def _load_neural(path: str | Path) -> NeuralBaseline:
    """Load a StructDiffusion-style model file (imports torch on first use)."""
    from spg.baselines.checkpoint import load_baseline

    return load_baseline(path)


BASELINE_KINDS: Registry[BaselineKind] = Registry("baseline kind")
for _name, _kind in {
    "neural": BaselineKind(
        "StructDiffusion-style transformer: language + object tokens -> block selection and a DDPM "
        "over target positions (the denoiser predicts the clean targets), a learned discriminator for SD+G",
        _train_neural,
        _load_neural,
    ),
    "neural-regression": BaselineKind(
        "the same transformer regressing target positions directly (for the diffusion-vs-regression "
        "comparison; SD+G then has one sample, nothing to reject)",
        _train_regression,
        _load_neural,
    ),
}.items():
    BASELINE_KINDS.register(_name, _kind)


@dataclass(frozen=True)
class Variant:
    """How a trained model is used at evaluation.

    grounder: the blocks to move are given (the gold structure's blocks: the paper's perfect
    object grounder) instead of chosen by the selector; samples: diffusion samples drawn, the
    one the discriminator ranks first kept (1 = no rejection); discriminator: the name of the
    ranking in spg.baselines.predict.DISCRIMINATORS ("learned": the trained classifier, as
    StructDiffusion's; "analytic": support/overlap rules); predictor: "diffusion" (the trained
    networks) or "nearest" (spg.baselines.memorise: the nearest training demonstration copied).
    """

    model: str
    grounder: bool
    samples: int
    description: str
    discriminator: str = "learned"
    predictor: str = "diffusion"


VARIANTS: dict[str, Variant] = {
    "SD": Variant("SD", False, 1, "the selector chooses the blocks; one diffusion sample"),
    "SD+G": Variant(
        "SD+G",
        True,
        4,
        "perfect grounder (the gold structure's blocks) and 4 diffusion samples, the one the learned "
        "discriminator (a transformer trained on the demonstrations' keyframes against perturbed ones) "
        "ranks most plausible kept",
        "learned",
    ),
    "SD+G(16)": Variant(
        "SD+G(16)",
        True,
        16,
        "as SD+G with 16 diffusion samples for the learned discriminator to choose among",
        "learned",
    ),
    "SD+G(analytic)": Variant(
        "SD+G(analytic)",
        True,
        4,
        "as SD+G, the samples ranked by an analytic check instead (every block on the table or on a "
        "block, no overlaps)",
        "analytic",
    ),
}
VARIANTS["NN"] = Variant(
    "NN",
    True,
    1,
    "memorising calibration: the training demonstration of the same concept and nearest size (sketch "
    "parser) copied onto the grounded blocks; a yardstick, not a learner",
    "analytic",
    "nearest",
)
REPORT_VARIANTS: tuple[str, ...] = ("SD", "SD+G")  # the rows of the report (the paper's two)
