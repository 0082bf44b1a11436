"""New words in the normal flow: before `spg learn` (or `spg do --demos`) learns a concept from
images-only demonstrations, every colour word their instructions name that the grounding network
does not know is learned first (spg.perception.new_word: one new embedding, everything else frozen;
paper App. "Disentanglement"), and the checkpoint is saved, so perception then reads the word.

Only colour words can be learned this way (a new shape word would need the shape space to
grow the same way; not built): an unknown shape word is a BadInputError (exit 2), and so is a
colour word the demonstrations cannot teach (no visible block placed). Demonstrations that carry
scenes name their blocks' words themselves: nothing is learned for them.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Callable, Sequence

from spg.core.errors import BadInputError
from spg.demos.images_schema import is_images_only, load_images_demonstration
from spg.ground.demonstration import ImagesDemonstration
from spg.perception.grounding_net import Grounder
from spg.perception.grounding_train import CHECKPOINT_FILE, GroundingReport, ensure_grounder, save_grounder
from spg.perception.new_word import NewWordConfig, NewWordError, learn_color_word
from spg.sketch import SketchError, parse_instruction

ANY = frozenset({None, "", "any", "block", "blocks", "object", "objects"})


@dataclass(frozen=True)
class LearnedWord:
    """A word learned before the concept: which, from how many demonstrations, the final loss."""

    word: str
    kind: str
    demonstrations: int
    loss: float

    def line(self, checkpoint: Path) -> str:
        """What the command prints."""
        return (
            f"new {self.kind} word {self.word!r}: learned first from {self.demonstrations} images-only "
            f"demonstration(s) (loss {self.loss:.3f}; everything else frozen) -> {checkpoint}"
        )


def _words(path: Path, instruction: str) -> tuple[str | None, str | None]:
    try:
        sketch = parse_instruction(instruction)
    except SketchError:
        return None, None  # the concept learner reports an unreadable instruction itself
    return sketch.color, sketch.shape


def learn_new_words(
    files: Sequence[Path],
    directory: Path,
    log: Callable[[str], None],
    config: NewWordConfig = NewWordConfig(),
) -> list[LearnedWord]:
    """Learn every colour word the demonstrations' instructions name that the network of `directory`
    lacks; save the network there. Only reads the network when some file is images-only."""
    images = [f for f in files if is_images_only(f)]
    if not images:
        return []
    grounder: Grounder = ensure_grounder(directory, log)
    colors, shapes = set(grounder.config.colors), set(grounder.config.shapes)
    wanted: dict[str, list[tuple[ImagesDemonstration, Path]]] = {}
    for f in images:
        demo = load_images_demonstration(f)
        color, shape = _words(f, demo.instruction)
        if shape not in ANY and shape not in shapes:
            raise BadInputError(
                f"{f}: instruction: the shape word {shape!r} is new to the grounding network, and only "
                f"new colour words can be learned from demonstrations (known shapes: {', '.join(sorted(shapes))})"
            )
        if color not in ANY and color is not None and color not in colors:
            wanted.setdefault(color, []).append((demo, f.parent))
    learned = []
    for word, demos in wanted.items():
        try:
            result = learn_color_word(word, demos, grounder, config)
        except NewWordError as err:
            raise BadInputError(
                f"{demos[0][1] / 'demo.json'}: instruction: cannot learn {word!r}: {err}"
            ) from None
        grounder = result.grounder
        path = save_grounder(
            grounder, directory, GroundingReport(0, 0.0, float("nan"), float("nan")), CHECKPOINT_FILE
        )
        item = LearnedWord(word, "colour", len(demos), result.losses[-1])
        log(item.line(path))
        learned.append(item)
    return learned
