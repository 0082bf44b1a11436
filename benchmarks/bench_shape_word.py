"""Benchmark a new shape word learned in the normal flow (`spg learn`, spg.perception.word_learning).

    PYTHONPATH=. python benchmarks/bench_shape_word.py [--neural-dir DIR] [--words cube,lego]
        [--demos 3] [--test-scenes 20] [--out DIR]

For each word: the grounding network of DIR with that shape word taken out (its embedding row
dropped: a network that does not know the word, though its features were trained with the
shape in view: an upper bound on what a network that never saw it could do) learns it from
`--demos` images-only towers of red blocks of that shape (sizes 3, 4, 5), as `spg learn`
does (learn_new_words: everything else frozen). Prints, on held-out renders of every colour
(blocks with nothing resting on them; covered ones hide what tells a cube from a lego brick),
whether P(word) >= 0.5 exactly on that shape, and the known shape words' logits before and after
(identical: they do not depend on the new word).
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import torch

from spg.demos.generate import write_demo_set
from spg.neural.planner_modules import default_dir
from spg.perception.grounding_data import render_crops
from spg.perception.grounding_net import Grounder, GrounderConfig
from spg.perception.grounding_train import (
    CHECKPOINT_FILE,
    GroundingReport,
    ensure_grounder,
    load_grounder,
    save_grounder,
)
from spg.perception.scenes import SceneRecipe
from spg.perception.word_learning import learn_new_words


def without_shape(g: Grounder, word: str) -> Grounder:
    """A copy of `g` that does not know the shape `word` (its embedding row dropped)."""
    keep = [i for i, s in enumerate(g.config.shapes) if s != word]
    c = g.config
    out = Grounder(GrounderConfig(c.colors, tuple(c.shapes[i] for i in keep), c.width, c.feature, c.embed))
    state = dict(g.state_dict())
    state["shape_emb"] = g.shape_emb.detach()[keep]
    out.load_state_dict(state)
    out.eval()
    return out


def main() -> None:
    """Run and print."""
    ap = argparse.ArgumentParser()
    ap.add_argument("--neural-dir", type=Path, default=None)
    ap.add_argument("--words", default="cube,lego")
    ap.add_argument("--demos", type=int, default=3)
    ap.add_argument("--test-scenes", type=int, default=20)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()
    torch.set_num_threads(1)
    full = ensure_grounder(args.neural_dir or default_dir())
    data = render_crops(
        range(90_000, 90_000 + args.test_scenes), recipe=SceneRecipe(min_blocks=8, max_blocks=16)
    )
    crops = torch.from_numpy(data.crops)
    loose = ~np.asarray(data.covered, bool)
    root = args.out or Path(tempfile.mkdtemp(prefix="bench_shape_word_"))
    for word in args.words.split(","):
        folder = root / word
        before = without_shape(full, word)
        save_grounder(before, folder / "neural", GroundingReport(0, 0.0, float("nan"), float("nan")))
        sizes = [3 + k % 3 for k in range(args.demos)]
        write_demo_set(
            "tower", None, None, sizes, 1, 7, folder / "demos", observations="images", color="red", shape=word
        )
        t = time.perf_counter()
        files = sorted((folder / "demos").glob("*/demo.json"))
        learned = learn_new_words(files, folder / "neural", print)
        seconds = time.perf_counter() - t
        after = load_grounder(folder / "neural" / CHECKPOINT_FILE)
        with torch.no_grad():
            _, s0 = before(crops)
            _, s1 = after(crops)
        p = torch.sigmoid(s1[:, after.config.shapes.index(word)]).numpy()
        truth = np.array([s == word for s in data.shapes])
        ok = (p >= 0.5) == truth
        same = bool(torch.equal(s0, s1[:, : len(before.config.shapes)]))
        print(
            f"{word}: learned {[w.word for w in learned]} from {len(files)} demonstrations of red {word}s in "
            f"{seconds:.0f} s; held-out ({args.test_scenes} scenes, {int(loose.sum())} uncovered blocks, "
            "every colour): "
            f"P({word}) >= 0.5 right {ok[loose].mean():.3f} (on {word}s {ok[loose & truth].mean():.3f}, "
            f"on others {ok[loose & ~truth].mean():.3f}); covered blocks {ok[~loose].mean():.3f}; "
            f"known shape logits unchanged: {same}"
        )


if __name__ == "__main__":
    main()
