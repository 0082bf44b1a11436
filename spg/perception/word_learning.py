"""New words in the normal flow: before `spg learn` (or `spg do --demos`) learns a concept from
images-only demonstrations, every colour word their instructions name that the grounding network
does not know is learned first (spg.perception.new_word: one new embedding, everything else frozen;
paper App. "Disentanglement"), and the checkpoint is saved, so perception then reads the word.

Shape words are learned the same way in the shape space (spg.perception.new_shape_word), after
the colour words, so an instruction naming a new colour and a new shape learns the colour first
(its selection needs no shape) and then the shape with that colour known. A word the
demonstrations cannot teach (no visible block placed; for a shape, frozen features that do not
tell it apart from the known shapes) is a BadInputError (exit 2) naming the demonstration.
Demonstrations that carry scenes name their blocks' words themselves: nothing is learned for them.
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
from spg.perception.new_shape_word import learn_shape_word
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
    """Learn every colour word, then every shape word, the demonstrations' instructions name that the
    network of `directory` lacks; save the network there after each. Only reads the network when
    some file is images-only."""
    images = [f for f in files if is_images_only(f)]
    if not images:
        return []
    grounder: Grounder = ensure_grounder(directory, log)
    colors, shapes = set(grounder.config.colors), set(grounder.config.shapes)
    new_colors: dict[str, list[tuple[ImagesDemonstration, Path]]] = {}
    new_shapes: dict[str, list[tuple[ImagesDemonstration, Path]]] = {}
    for f in images:
        demo = load_images_demonstration(f)
        color, shape = _words(f, demo.instruction)
        if color not in ANY and color is not None and color not in colors:
            new_colors.setdefault(color, []).append((demo, f.parent))
        if shape not in ANY and shape is not None and shape not in shapes and shape != "die":
            new_shapes.setdefault(shape, []).append((demo, f.parent))
    learned = []
    for kind, wanted in (("colour", new_colors), ("shape", new_shapes)):
        for word, demos in wanted.items():
            try:
                learn = learn_color_word if kind == "colour" else learn_shape_word
                result = learn(word, demos, grounder, config)
            except NewWordError as err:
                raise BadInputError(
                    f"{demos[0][1] / 'demo.json'}: instruction: cannot learn the {kind} word {word!r}: {err}"
                ) from None
            grounder = result.grounder
            path = save_grounder(
                grounder, directory, GroundingReport(0, 0.0, float("nan"), float("nan")), CHECKPOINT_FILE
            )
            item = LearnedWord(word, kind, len(demos), result.losses[-1])
            log(item.line(path))
            learned.append(item)
    return learned
