"""What the neural baseline learns from: numbers as values, paraphrases, generated demonstrations,
the validation split, the memorising calibration, the audit's shortcut check."""

import numpy as np
import pytest
import torch

from spg.baselines.augment import expand, paraphrases, task_of
from spg.baselines.batching import collate
from spg.baselines.checkpoint import BaselineError
from spg.baselines.features import (
    ATTR_COLORS,
    ATTR_SHAPES,
    NUM,
    UNK,
    build_vocab,
    demo_example,
    encode_numbers,
    encode_words,
)
from spg.baselines.train import TrainConfig, _split, load_demos


def test_sizes_are_numbers_so_unseen_sizes_are_not_unknown_words():
    vocab = build_vocab(["build a tower of size 3 using red cubes", "make a row of four blue dice"])
    assert NUM in vocab and "3" not in vocab and "4" not in vocab
    test = "build a tower of size 9 using red cubes"
    ids = encode_words(test, vocab)
    assert vocab.index(UNK) not in ids and ids[5] == vocab.index(NUM)
    assert encode_numbers(test)[5] == 9.0 and encode_numbers("make a row of ten cubes")[4] == 10.0
    # the old vocabulary (digits as words) still encodes: a version-2 checkpoint keeps working
    old = build_vocab(["build a tower of size 3"], numbers=False)
    assert "3" in old and encode_words("tower of size 7", old)[-1] == old.index(UNK)


def test_the_digits_of_a_name_are_words_not_sizes():
    texts = [f"{n}_lanogaid of size 3 made from red cubes" for n in (513, 522, 531)]
    vocab = build_vocab(texts)
    ids = [encode_words(t, vocab) for t in texts]
    assert len({i[0] for i in ids}) == 3 and vocab.index(NUM) not in {i[0] for i in ids}
    assert all(encode_numbers(t, vocab)[:1] == [0.0] and encode_numbers(t, vocab)[4] == 3.0 for t in texts)
    # a vocabulary without them (checkpoints before the change) reads them as numbers, as it was trained
    before = ("<pad>", UNK, NUM, "lanogaid", "of", "size")
    assert (
        encode_words(texts[0], before)[0] == before.index(NUM)
        and encode_numbers(texts[0], before)[0] == 513.0
    )
    # a size written on its own stays a number
    assert encode_numbers("a row of 7", vocab)[-1] == 7.0


def test_paraphrases_keep_the_task_and_can_change_only_the_attributes():
    rng = np.random.default_rng(0)
    text = "build a staircase of size 4 using cyan lego blocks"
    same = paraphrases(text, 12, rng, random_attributes=False)
    assert same[0] == text and len(set(same)) > 6
    assert all(task_of(t) == task_of(text) for t in same)
    other = paraphrases(text, 12, rng, random_attributes=True)
    tasks = [task_of(t) for t in other]
    assert all(t is not None and (t.concept, t.sizes) == ("staircase", (4,)) for t in tasks)
    assert len({(t.color, t.shape) for t in tasks if t}) > 3
    assert paraphrases("stack them up nicely", 3, rng, True) == ["stack them up nicely"] * 3


def test_generated_demonstrations_cycle_concepts_and_sizes_of_dataset_one():
    from spg.baselines.generated import generated_demos
    from spg.concepts import CURRICULUM

    demos = generated_demos(len(CURRICULUM) + 2, seed=3)
    tasks = [task_of(d.instruction) for d in demos]
    assert [t.concept for t in tasks[:3]] == list(CURRICULUM[:3]) and tasks[0].sizes == (3,)
    assert tasks[len(CURRICULUM)].sizes == (4,)
    ex = demo_example(demos[2])  # CURRICULUM[2] at size 3
    assert ex.moved.sum() >= 3
    again = generated_demos(3, seed=3)
    assert [d.instruction for d in again] == [d.instruction for d in demos[:3]]
    names = generated_demos(1, dataset="II")
    assert task_of(names[0].instruction).concept != CURRICULUM[0]  # reversed name


def test_validation_holds_out_only_tasks_that_keep_a_demonstration(tiny_data):
    demos, _ = load_demos([tiny_data / "I"])
    examples = [demo_example(d) for d in demos]
    train, val = _split(examples, 0.3, np.random.default_rng(0))
    assert val == [] and len(train) == len(examples)  # one demonstration per task
    doubled = examples + examples
    train, val = _split(doubled, 0.3, np.random.default_rng(0))
    assert len(val) == round(0.3 * len(doubled))
    seen = {(task_of(doubled[i].instruction).concept, task_of(doubled[i].instruction).sizes) for i in train}
    assert all(
        (task_of(doubled[i].instruction).concept, task_of(doubled[i].instruction).sizes) in seen for i in val
    )


def test_bad_training_config_is_one_line_naming_the_field():
    with pytest.raises(BaselineError, match="field val_fraction: 1.5"):
        TrainConfig(val_fraction=1.5)
    with pytest.raises(BaselineError, match="field objective"):
        TrainConfig(objective="flow")


def test_expanded_rows_are_grouped_per_example(tiny_data):
    demos, _ = load_demos([tiny_data / "I"])
    examples = [demo_example(d) for d in demos[:3]]
    rows = expand(examples, 4, np.random.default_rng(1), True)
    assert len(rows) == 12 and all(rows[4 * i].instruction == e.instruction for i, e in enumerate(examples))
    assert all(  # bitwise: the rows carry copies of each example's targets
        np.array_equal(rows[4 * i + j].targets, e.targets) for i, e in enumerate(examples) for j in range(4)
    )


def test_the_memorising_row_copies_the_nearest_training_structure(tiny_model, tiny_data):
    from spg.baselines.memorise import predict_nearest
    from spg.baselines.predict import Query

    demos, _ = load_demos([tiny_data / "I"])
    d = next(x for x in demos if task_of(x.instruction).concept == "tower")
    ex = demo_example(d)
    grounded = frozenset(i for i, m in zip(ex.ids, ex.moved) if m)
    p = predict_nearest(tiny_model.training["memory"], [Query(ex, 0.0, grounded)])[0]
    got = np.sort(p.targets[ex.moved][:, 2])
    assert np.allclose(got, np.sort(ex.targets[ex.moved][:, 2]), atol=1e-3)


def test_the_grounded_denoiser_does_not_see_colour_or_shape(tiny_model, tiny_data):
    """The audit's shortcut: recolouring a training scene's structure must not change the denoiser's
    output (it is given the blocks; their looks and the instruction's colour words carry nothing)."""
    from spg.baselines.diagnostics import fit, recoloured

    assert tiny_model.denoiser.config.attributes is False
    demos, _ = load_demos([tiny_data / "I"])
    examples = [demo_example(d) for d in demos]
    re = recoloured(examples)
    assert any(a.colors != b.colors for a, b in zip(examples, re))
    for a, b in zip(examples, re):  # the structure's blocks now have the kind the instruction names
        t = task_of(b.instruction)
        kinds = {(c, s) for c, s, m in zip(b.colors, b.shapes, a.moved) if m}
        assert kinds == {(ATTR_COLORS.index(t.color), ATTR_SHAPES.index(t.shape))}
    b1, b2 = collate(examples, tiny_model.vocab), collate(re, tiny_model.vocab)
    t = torch.zeros(len(examples), dtype=torch.long)
    with torch.no_grad():
        out = [
            tiny_model.denoiser(b1.words, b.colors, b.shapes, b1.positions, b1.moved, b1.targets, t, b1.mask)
            for b in (b1, b2)
        ]
    assert torch.allclose(out[0], out[1])  # same words: the object tokens' colours do not matter
    a, r = fit(tiny_model, demos, examples, iou=False), fit(tiny_model, demos, re, iou=False)
    assert np.isfinite(a.error) and np.isfinite(r.error)
