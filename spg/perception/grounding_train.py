"""Training the grounding network from scratch on crops of our renders; its checkpoint; its accuracy."""

from __future__ import annotations

import time
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any, Callable, Sequence

import numpy as np
import torch
import torch.nn.functional as F
from torch.optim.swa_utils import AveragedModel

from spg.core.errors import SpgError
from spg.core.files import atomic_target
from spg.perception.defaults import GROUNDING_SCENES
from spg.perception.grounding_data import CropSet, concat_crops, render_crops
from spg.perception.grounding_net import Grounder, GrounderConfig
from spg.perception.scenes import LOOSE_RECIPE, SceneRecipe
from spg.world.config import COLORS, SHAPES, WorldConfig

CHECKPOINT_FORMAT = "spg-grounding-checkpoint"
CHECKPOINT_VERSION = 3
CHECKPOINT_FILE = "grounding.pt"


class GroundingCheckpointError(SpgError):
    """A grounding checkpoint that cannot be used: names the file and the problem (exit 2)."""


@dataclass(frozen=True)
class GroundingTrainConfig:
    """Training data (scenes rendered) and optimisation; seeds fix the result.

    scenes: random training scenes (about 15 crops each); `loose_fraction` of them hold only
    loose blocks (10-40 at random yaws, as the test tasks lay them out: LOOSE_RECIPE).
    epochs, batch, lr: Adam. rgb_jitter: std of brightness scaling applied to training crops
    (augmentation). shape_evidence: render each training block drawn as the other shapes too
    (spg.perception.shape_evidence, about 0.15 s per scene) and train a block whose shape does
    not show towards every shape it looks like (`shape_targets`); else the covered cube/lego
    rule. average_last: the weights are the average of those after each of this last fraction
    of the epochs (stochastic weight averaging, torch.optim.swa_utils), which steadies the
    result across seeds. Measured on 100 held-out scenes, shape accuracy over the blocks whose
    shape shows, seeds 0 / 1 / 2: neither 0.984 / 0.993 / 0.992; averaging alone 0.989 /
    0.993 / 0.991; shape evidence alone 0.991 / 0.993 / 0.991; both (the defaults) 0.992 /
    0.992 / 0.993.
    """

    scenes: int = GROUNDING_SCENES
    loose_fraction: float = 0.35
    seed: int = 0
    epochs: int = 40
    batch: int = 128
    lr: float = 3e-3
    average_last: float = 0.25
    rgb_jitter: float = 0.08
    threads: int = 1
    shape_evidence: bool = True
    colors: tuple[str, ...] = COLORS
    shapes: tuple[str, ...] = SHAPES


@dataclass(frozen=True)
class GroundingReport:
    """What training did: crops used, seconds, training accuracies."""

    crops: int
    seconds: float
    color_accuracy: float
    shape_accuracy: float


def _targets(words: tuple[str, ...], vocab: tuple[str, ...]) -> torch.Tensor:
    """Indices of words in a vocabulary."""
    index = {w: i for i, w in enumerate(vocab)}
    return torch.tensor([index[w] for w in words], dtype=torch.long)


def shape_targets(data: CropSet, shapes: tuple[str, ...]) -> torch.Tensor:
    """(N, shapes) target probabilities: one-hot, or spread evenly over the shapes that look alike.

    With `data.shape_change` (counterfactual renders): a crop's own shape and every shape whose
    render is the same image (`CropSet.alike`: a covered lego brick and a covered cube; a die
    whose visible sliver carries no pip and a cube). Without it: "cube or lego" (half each) for
    a covered cube or lego brick.
    """
    out = F.one_hot(_targets(data.shapes, shapes), len(shapes)).float()
    if len(data.shape_change) == len(data.shapes):
        for i in range(len(data.shapes)):
            alike = [s for s in data.alike(i) if s in shapes]
            if alike:
                for s in alike:
                    out[i, shapes.index(s)] = 1.0
                out[i] /= out[i].sum()
        return out
    if "cube" in shapes and "lego" in shapes:
        alike_rows = torch.tensor(
            [c and s in ("cube", "lego") for c, s in zip(data.covered, data.shapes)], dtype=torch.bool
        )
        pair = torch.zeros(len(shapes))
        pair[shapes.index("cube")] = pair[shapes.index("lego")] = 0.5
        out[alike_rows] = pair
    return out


def fit_grounder(data: CropSet, config: GroundingTrainConfig) -> tuple[Grounder, GroundingReport]:
    """Train a Grounder on labelled crops.

    Loss: cross-entropy over the words of each space (ranks the right word first) plus binary
    cross-entropy per word (calibrates each word's own probability, which `filter` uses).
    A covered cube or lego brick (a block on top hides the studs: the two render alike, pixel
    for pixel) has the shape target "cube or lego", half each (`shape_targets`): the network
    learns that it cannot tell, instead of guessing from cues that mislead it on other blocks,
    and tracking through keyframes (spg.perception.demos) weighs such a keyframe as no evidence.
    """
    torch.set_num_threads(config.threads)
    torch.manual_seed(config.seed)
    t0 = time.perf_counter()
    model = Grounder(GrounderConfig(config.colors, config.shapes))
    x = torch.from_numpy(data.crops)
    yc = _targets(data.colors, config.colors)
    ys = shape_targets(data, config.shapes)
    opt = torch.optim.Adam(model.parameters(), lr=config.lr)
    start_avg = config.epochs - int(round(config.average_last * config.epochs))
    averaged: AveragedModel | None = None
    gen = torch.Generator().manual_seed(config.seed)
    n = len(x)
    for _epoch in range(config.epochs):
        model.train()
        order = torch.randperm(n, generator=gen)
        for i in range(0, n, config.batch):
            idx = order[i : i + config.batch]
            xb = x[idx].clone()
            scale = 1.0 + config.rgb_jitter * torch.randn(len(idx), 1, 1, 1, generator=gen)
            xb[:, :3] = (xb[:, :3] * scale).clamp(0.0, 1.0)
            cl, sl = model(xb)
            loss = (
                F.cross_entropy(cl, yc[idx])
                + F.cross_entropy(sl, ys[idx])
                + F.binary_cross_entropy_with_logits(cl, F.one_hot(yc[idx], len(config.colors)).float())
                + F.binary_cross_entropy_with_logits(sl, ys[idx])
            )
            opt.zero_grad()
            loss.backward()
            opt.step()
        if _epoch >= start_avg and config.average_last > 0:
            if averaged is None:
                averaged = AveragedModel(model)
            averaged.update_parameters(model)  # the first call copies, later ones average
    if averaged is not None:
        model.load_state_dict(averaged.module.state_dict())
    model.eval()
    with torch.no_grad():
        cl, sl = model(x)
    report = GroundingReport(
        n,
        time.perf_counter() - t0,
        float((cl.argmax(1) == yc).float().mean()),
        float((sl.argmax(1) == _targets(data.shapes, config.shapes)).float().mean()),
    )
    return model, report


def train_grounding(
    config: GroundingTrainConfig = GroundingTrainConfig(),
    world: WorldConfig = WorldConfig(),
    recipe: SceneRecipe = SceneRecipe(),
    on_scene: Callable[[int], None] | None = None,
) -> tuple[Grounder, GroundingReport]:
    """Render `config.scenes` training scenes (seeds from config.seed), crop, and fit the network.

    `recipe` makes the mixed scenes (towers, rows, loose blocks); the loose-only ones use LOOSE_RECIPE.
    """
    base = 1_000_000 * (config.seed + 1)
    n_loose = int(round(config.scenes * config.loose_fraction))
    mixed = render_crops(
        range(base, base + config.scenes - n_loose),
        world,
        recipe,
        on_scene=on_scene,
        with_evidence=config.shape_evidence,
    )
    loose = render_crops(
        range(base + 500_000, base + 500_000 + n_loose),
        world,
        LOOSE_RECIPE,
        on_scene=on_scene,
        with_evidence=config.shape_evidence,
    )
    return fit_grounder(concat_crops(mixed, loose), config)


def save_grounder(
    model: Grounder, directory: Path, report: GroundingReport, name: str = CHECKPOINT_FILE
) -> Path:
    """Write the grounding checkpoint atomically (architecture, words, weights, training report)."""
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / name
    payload = {
        "format": CHECKPOINT_FORMAT,
        "version": CHECKPOINT_VERSION,
        "config": asdict(model.config),
        "report": asdict(report),
        "state_dict": model.state_dict(),
    }
    with atomic_target(path) as tmp:
        torch.save(payload, tmp)
    return path


def load_grounder(path: Path) -> Grounder:
    """A grounding network from its checkpoint, or GroundingCheckpointError naming the file."""
    if not path.is_file():
        raise GroundingCheckpointError(
            f"{path}: grounding checkpoint missing (run `spg pretrain` to create it)"
        )
    try:
        payload: Any = torch.load(path, map_location="cpu", weights_only=True)
        cfg = payload["config"]
        if payload.get("format") != CHECKPOINT_FORMAT or payload.get("version") != CHECKPOINT_VERSION:
            raise ValueError("not an SPG grounding checkpoint of this version")
        model = Grounder(
            GrounderConfig(
                tuple(cfg["colors"]),
                tuple(cfg["shapes"]),
                int(cfg["width"]),
                int(cfg["feature"]),
                int(cfg["embed"]),
            )
        )
        model.load_state_dict(payload["state_dict"])
    except Exception as exc:  # torch raises many types for truncated or foreign files
        raise GroundingCheckpointError(
            f"{path}: unusable grounding checkpoint ({type(exc).__name__}: {str(exc)[:160]}); re-run `spg pretrain`"
        ) from None
    model.eval()
    return model


def ensure_grounder(directory: Path, log: Callable[[str], None] = print) -> Grounder:
    """The grounding network of `directory`; when missing, trained on GROUNDING_SCENES renders (~3 min), saved."""
    path = directory / CHECKPOINT_FILE
    if path.is_file():
        return load_grounder(path)
    log(f"{path}: no grounding checkpoint -> training the grounding network on renders now")
    model, report = train_grounding()
    save_grounder(model, directory, report)
    log(f"grounding trained on {report.crops} crops in {report.seconds:.0f} s -> {path}")
    return model


def accuracy_table(model: Grounder, data: CropSet) -> dict[str, Any]:
    """Colour and shape accuracy (argmax) and confusion matrices (rows: truth, columns: predicted).

    Also the accuracy over the blocks nothing rests on (`accuracy_uncovered`), and over the blocks
    whose shape shows: `accuracy_shows` over the `shows` blocks that some pixel tells from every
    other shape (counterfactual renders, spg.perception.shape_evidence; only with
    `data.shape_change`), with `accuracy_by_evidence` = [pixels, accuracy, blocks] over the blocks
    with at least that many; `accuracy_determinable`, the older rule, over all but the covered
    cubes and lego bricks. A lego brick with a block on it hides its studs inside that block:
    its image is the image of a covered cube, pixel for pixel, so one keyframe cannot tell the
    two apart; likewise a die whose visible sliver carries no pip.

    `accuracy` is over the crops read (detections with a pixel of their own); a block matched to
    a detection that shows none reads nothing and counts as wrong in `accuracy_visible` (over
    the blocks with >= 1 pixel in the simulator's instance mask) and `accuracy_all` (over every
    matched block); `unread` / `unread_visible` count those.
    """
    with torch.no_grad():
        cl, sl = model(torch.from_numpy(data.crops))
    cfg = model.config
    out: dict[str, Any] = {"n": len(data.crops)}
    for key, logits, words, vocab in (
        ("color", cl, data.colors, cfg.colors),
        ("shape", sl, data.shapes, cfg.shapes),
    ):
        truth_vocab = tuple(sorted(set(words), key=lambda w: vocab.index(w) if w in vocab else len(vocab)))
        pred = logits.argmax(1).numpy()
        conf = _confusion(truth_vocab, vocab, words, pred)
        correct = sum(vocab[int(p)] == t for t, p in zip(words, pred))
        top = [i for i in range(len(words)) if not data.covered[i]]
        seen = [i for i in range(len(words)) if not (data.covered[i] and data.shapes[i] in ("cube", "lego"))]
        vis_read = int((data.visible >= 1).sum())
        vis_correct = sum(vocab[int(pred[i])] == words[i] for i in range(len(words)) if data.visible[i] >= 1)
        unread_vis = int((data.unread >= 1).sum())
        out[key] = {
            "accuracy": correct / max(len(words), 1),
            "accuracy_visible": vis_correct / max(vis_read + unread_vis, 1),
            "accuracy_all": correct / max(len(words) + len(data.unread), 1),
            "unread": len(data.unread),
            "unread_visible": unread_vis,
            "accuracy_uncovered": sum(vocab[int(pred[i])] == words[i] for i in top) / max(len(top), 1),
            "uncovered": len(top),
            "accuracy_determinable": sum(vocab[int(pred[i])] == words[i] for i in seen) / max(len(seen), 1),
            "determinable": len(seen),
            **_by_evidence(data, words, pred, vocab, truth_vocab),
            "accuracy_by_visibility": [
                [
                    t,
                    sum(vocab[int(pred[i])] == words[i] for i in range(len(words)) if data.visible[i] >= t)
                    / max(int((data.visible >= t).sum()), 1),
                    int((data.visible >= t).sum()),
                ]
                for t in (1, 20)
            ],
            "rows": list(truth_vocab),
            "columns": list(vocab),
            "confusion": conf.tolist(),
        }
    return out


EVIDENCE_STEPS = (1, 3, 10)
"""Pixel counts at which accuracy is reported by how much of the shape shows."""


def _confusion(
    rows: tuple[str, ...], columns: tuple[str, ...], words: Sequence[str], pred: np.ndarray
) -> np.ndarray:
    """Counts of (true word, predicted word index), rows and columns in the order given."""
    conf = np.zeros((len(rows), len(columns)), dtype=int)
    for t, p in zip(words, pred):
        conf[rows.index(t), int(p)] += 1
    return conf


def _by_evidence(
    data: CropSet,
    words: tuple[str, ...],
    pred: np.ndarray,
    vocab: tuple[str, ...],
    rows: tuple[str, ...],
) -> dict[str, Any]:
    """Accuracy and confusion over the crops whose block's shape shows (>= 1 pixel changes when it
    is drawn as any other shape), and accuracy by the pixels that show it; {} without evidence."""
    if len(data.shape_change) != len(words):
        return {}
    ok = np.array([vocab[int(p)] == t for t, p in zip(words, pred)], bool)
    ev = data.evidence
    by = [
        [k, float(ok[ev >= k].mean()) if (ev >= k).any() else float("nan"), int((ev >= k).sum())]
        for k in EVIDENCE_STEPS
    ]
    shows = ev >= 1
    confusion = _confusion(rows, vocab, [w for w, m in zip(words, shows) if m], pred[shows])
    return {
        "accuracy_shows": by[0][1],
        "shows": by[0][2],
        "accuracy_by_evidence": by,
        "confusion_shows": confusion.tolist(),
    }
