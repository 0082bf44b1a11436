"""The chocolate experiment: learn a colour from 3 demonstrations, measure selection and forgetting, plot."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import torch  # noqa: E402

from spg.demos.generate import write_demo_set  # noqa: E402
from spg.demos.images_schema import load_images_demonstration  # noqa: E402
from spg.perception.grounding_data import CropSet, render_crops  # noqa: E402
from spg.perception.grounding_net import Grounder  # noqa: E402
from spg.perception.new_word import NewWordConfig, learn_color_word, selection_accuracy  # noqa: E402
from spg.perception.scenes import SceneRecipe  # noqa: E402
from spg.world.config import COLORS  # noqa: E402


@dataclass(frozen=True)
class NewWordReport:
    """Numbers of the experiment (accuracies in [0, 1]; forgetting in percentage points)."""

    word: str
    demos: int
    steps_iterations: int
    selection_accuracy: float
    color_accuracy_before: float
    color_accuracy_after: float
    shape_accuracy_before: float
    shape_accuracy_after: float
    forgetting_points: float
    test_crops: int
    figure: str


def _accuracies(model: Grounder, data: CropSet, known_only: bool) -> tuple[float, float]:
    """Colour (over crops of known colours) and shape accuracy of argmax predictions."""
    with torch.no_grad():
        cl, sl = model(torch.from_numpy(data.crops))
    colors, shapes = model.config.colors, model.config.shapes
    keep = [i for i, c in enumerate(data.colors) if not known_only or c in COLORS]
    pc = cl.argmax(1).tolist()
    ps = sl.argmax(1).tolist()
    ca = sum(colors[pc[i]] == data.colors[i] for i in keep) / max(len(keep), 1)
    sa = sum(shapes[ps[i]] == data.shapes[i] for i in range(len(ps))) / max(len(ps), 1)
    return ca, sa


def new_word_experiment(
    grounder: Grounder,
    out_dir: Path,
    word: str = "chocolate",
    other: str = "magenta",
    sizes: tuple[int, ...] = (3, 4, 5),
    test_scenes: int = 40,
    config: NewWordConfig = NewWordConfig(),
    seed: int = 0,
    log: Callable[[str], None] = lambda _m: None,
) -> tuple[Grounder, NewWordReport]:
    """Demonstrate `tower` with `word` blocks (one demo per size), learn the word, measure, plot."""
    log(f"demonstrations of towers of {word} blocks")
    paths = write_demo_set(
        "tower", None, None, list(sizes), 1, seed, out_dir / "demos", observations="images", color=word
    )
    demos = [(load_images_demonstration(p), p.parent) for p in paths]
    log("held-out test crops")
    recipe = SceneRecipe(min_blocks=8, max_blocks=20, colors=COLORS + (word,))
    test = render_crops(range(7_000_000 + seed * 1000, 7_000_000 + seed * 1000 + test_scenes), recipe=recipe)
    crops = torch.from_numpy(test.crops)
    probes = {
        f"{word}: P({word}) on {word} blocks": crops[[i for i, c in enumerate(test.colors) if c == word]],
        f"{other}: P({other}) on {other} blocks": crops[[i for i, c in enumerate(test.colors) if c == other]],
    }
    before = _accuracies(grounder, test, known_only=True)
    log(f"learning the embedding of {word!r} (everything else frozen)")
    result = learn_color_word(word, demos, grounder, config, probes)
    after = _accuracies(result.grounder, test, known_only=True)
    fig, ax = plt.subplots(figsize=(5.2, 3.2), dpi=110)
    for name, values in result.curves.items():
        ax.plot(range(1, len(values) + 1), values, label=name)
    ax.set_xlabel("iteration")
    ax.set_ylabel("mean probability")
    ax.set_ylim(-0.02, 1.02)
    ax.set_title(f"learning '{word}' from {len(demos)} demonstrations")
    ax.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    figure = out_dir / f"new_word_{word}.png"
    fig.savefig(figure)
    plt.close(fig)
    report = NewWordReport(
        word,
        len(demos),
        config.iterations,
        selection_accuracy(result.grounder, crops, test.colors, word),
        before[0],
        after[0],
        before[1],
        after[1],
        100.0 * (before[0] - after[0]),
        len(test.crops),
        str(figure),
    )
    return result.grounder, report
