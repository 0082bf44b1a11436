"""The grounding network's decisions on hand-made crops: own-pixel statistics, logits, filter, selection.

tests/perception/test_grounding.py trains the tiny network and checks what it learns; these
pin what each piece computes (a die's pips, lego studs' band, the cosine logits, a new word that
moves nothing, `filter`'s product, the gumbel choice's distribution), without training.
"""

from __future__ import annotations

import math

import pytest
import torch

from spg.perception.crops import CHANNELS
from spg.perception.grounding_net import (
    OWN_STATS,
    Attributes,
    Grounder,
    GrounderConfig,
    _pip_pixels,
    attributes,
    filter_mask,
    masked_gumbel_select,
    own_stats,
)

CFG = GrounderConfig(colors=("red", "blue", "green"), shapes=("cube", "dice"), width=4, feature=8, embed=5)


def crop(rgb=(0.8, 0.4, 0.2), own=(2, 8, 2, 8)) -> torch.Tensor:
    """One crop (1, 5, 16, 16): the block's own pixels (a 6x6 square) coloured `rgb`, the rest grey."""
    c = torch.full((1, CHANNELS, 16, 16), 0.5)
    c[0, 3:5] = 0.0
    r0, r1, c0, c1 = own
    for ch, v in enumerate(rgb):
        c[0, ch, r0:r1, c0:c1] = v
    c[0, 3, r0:r1, c0:c1] = 1.0
    return c


def test_pips_are_own_pixels_much_darker_than_the_block():
    c = crop(rgb=(0.8, 0.8, 0.8))
    c[0, :3, 3, 3:6] = 0.1  # three pips: below 0.35 x 0.8 = 0.28
    c[0, :3, 5, 3:5] = 0.3  # two dark pixels, not dark enough
    c[0, :3, 12, 12] = 0.0  # dark, not the block's
    assert _pip_pixels(c, c[:, 3]).tolist() == [3.0]
    assert _pip_pixels(crop(), crop()[:, 3]).tolist() == [0.0]
    empty = crop()
    empty[0, 3] = 0.0
    assert _pip_pixels(empty, empty[:, 3]).tolist() == [0.0]


def test_pip_darkness_is_relative_to_the_median_own_brightness():
    c = crop(rgb=(0.4, 0.4, 0.4))
    c[0, :3, 3, 3:5] = 0.12  # below 0.35 x 0.4 = 0.14: pips on a dark block
    c[0, :3, 2, 2:8] = 0.9  # a bright row does not move the median
    assert _pip_pixels(c, c[:, 3]).tolist() == [2.0]


def test_own_stats_colour_studs_and_pips():
    c = crop(rgb=(0.6, 0.3, 0.1))
    c[0, 4, 2, 2:6] = 0.7  # four own pixels in the stud band
    c[0, 4, 3, 2] = 0.58  # the band's bounds are outside it
    c[0, 4, 3, 3] = 0.8
    c[0, 4, 12, 12] = 0.7  # in the band, not the block's
    (s,) = own_stats(c).tolist()
    assert len(s) == OWN_STATS
    assert s[:3] == pytest.approx([0.6, 0.3, 0.1])
    assert s[3:6] == pytest.approx([0.6, 0.3, 0.1])  # chromaticity: RGB / its sum (1.0 here)
    assert s[6:8] == pytest.approx([4 / 36, 0.4])
    assert s[8:10] == pytest.approx([0.0, 0.0])


def test_own_stats_weights_chroma_and_caps():
    c = crop(rgb=(0.4, 0.4, 0.2))
    c[0, 4, 2:4, 2:8] = 0.7  # twelve stud pixels: the count's feature stops at 1
    c[0, :3, 6, 2:6] = 0.0  # four black pips: 4 / 3 stops at 1
    (s,) = own_stats(c).tolist()
    rgb = [(32 * v) / 36 for v in (0.4, 0.4, 0.2)]
    assert s[:3] == pytest.approx(rgb)
    assert s[3:6] == pytest.approx([v / sum(rgb) for v in rgb])
    assert s[6:10] == pytest.approx([12 / 36, 1.0, 4 / 36, 1.0])
    half = crop(rgb=(0.4, 0.4, 0.2))
    half[0, 3, 2:8, 2:8] = 0.5  # a half-weight mask: the same means
    assert own_stats(half)[0, :6].tolist() == pytest.approx([0.4, 0.4, 0.2, 0.4, 0.4, 0.2])
    none = crop()
    none[0, 3] = 0.0
    assert own_stats(none).tolist() == [[0.0] * OWN_STATS]  # no own pixel: zeros, not NaN


def test_logits_are_scaled_cosines_word_by_word():
    torch.manual_seed(0)
    net = Grounder(CFG)
    space = torch.tensor([[1.0, 0.0, 0.0, 0.0, 0.0], [0.0, 1.0, 0.0, 0.0, 0.0]])
    emb = torch.tensor([[2.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 3.0, 0.0, 0.0], [-1.0, 1.0, 0.0, 0.0, 0.0]])
    got = net.logits_against(space, emb)
    cos = torch.tensor([[1.0, 0.0, -1 / math.sqrt(2)], [0.0, 0.0, 1 / math.sqrt(2)]])
    assert torch.allclose(got, 8.0 * cos - 4.0)
    with torch.no_grad():
        net.scale.fill_(2.0)
        net.bias.fill_(1.0)
    assert torch.allclose(net.logits_against(space, emb), 2.0 * cos + 1.0)


def test_forward_gives_colour_and_shape_logits_from_unit_features():
    torch.manual_seed(0)
    net = Grounder(CFG)
    crops = torch.cat([crop(), crop(rgb=(0.1, 0.2, 0.9))])
    c, s = net.features(crops)
    assert c.shape == s.shape == (2, CFG.embed)
    assert torch.allclose(c.norm(dim=1), torch.ones(2)) and torch.allclose(s.norm(dim=1), torch.ones(2))
    assert not torch.allclose(c, s)
    cl, sl = net(crops)
    assert cl.shape == (2, 3) and sl.shape == (2, 2)
    assert torch.allclose(cl, net.logits_against(c, net.color_emb))
    assert torch.allclose(sl, net.logits_against(s, net.shape_emb))
    # an untrained network's logits lie within bias -/+ scale, reached by its own feature and its opposite
    with torch.no_grad():
        net.color_emb.copy_(torch.stack([c[0], -c[0], c[1]]))
    cl, _ = net(crops)
    assert cl[0, 0].item() == pytest.approx(4.0, abs=1e-5) and cl[0, 1].item() == pytest.approx(
        -12.0, abs=1e-5
    )
    assert cl[1, 2].item() == pytest.approx(4.0, abs=1e-5)


def test_a_new_colour_word_moves_no_known_logit():
    torch.manual_seed(0)
    net = Grounder(CFG).eval()
    crops = torch.cat([crop(), crop(rgb=(0.1, 0.2, 0.9))])
    word = torch.randn(CFG.embed)
    more = net.with_color("chocolate", word)
    assert more.config == GrounderConfig(
        ("red", "blue", "green", "chocolate"), ("cube", "dice"), width=4, feature=8, embed=5
    )
    assert not more.training
    # copies of the embeddings (no arithmetic): bitwise
    assert torch.equal(more.color_emb[3], word) and torch.equal(more.color_emb[:3], net.color_emb)
    with torch.no_grad():
        (c0, s0), (c1, s1) = net(crops), more(crops)
    # the same computation column by column (logits_against): equal, not merely close
    assert torch.equal(c1[:, :3], c0) and torch.equal(s1, s0) and c1.shape == (2, 4)
    assert torch.allclose(c1[:, 3], net.logits_against(net.features(crops)[0], word.reshape(1, -1))[:, 0])


def test_attributes_are_the_sigmoids_and_their_argmax():
    torch.manual_seed(0)
    net = Grounder(CFG).eval()
    crops = torch.cat([crop(), crop(rgb=(0.1, 0.2, 0.9))])
    got = attributes(net, crops)
    with torch.no_grad():
        cl, sl = net(crops)
    assert len(got) == 2
    for i, a in enumerate(got):
        assert list(a.colors) == ["red", "blue", "green"] and list(a.shapes) == ["cube", "dice"]
        assert list(a.colors.values()) == pytest.approx(torch.sigmoid(cl[i]).tolist())
        assert list(a.shapes.values()) == pytest.approx(torch.sigmoid(sl[i]).tolist())
    a = Attributes({"red": 0.2, "blue": 0.7, "green": 0.4}, {"cube": 0.3, "dice": 0.6})
    assert (a.color, a.shape) == ("blue", "dice")


def test_filter_is_the_product_of_the_two_words_probabilities():
    objs = [
        Attributes({"red": 0.5, "blue": 0.9}, {"cube": 0.4, "dice": 0.8}),
        Attributes({"red": 0.1, "blue": 0.2}, {"cube": 1.0, "dice": 0.3}),
    ]
    assert filter_mask(objs, "red", "cube") == pytest.approx([0.2, 0.1])
    assert filter_mask(objs, "blue", "die") == pytest.approx([0.72, 0.06])  # 'die' is 'dice'
    assert filter_mask(objs, "any", "dice") == pytest.approx([0.8, 0.3])
    for any_word in (None, "", "any", "block", "blocks", "object", "objects"):
        assert filter_mask(objs, "red", any_word) == pytest.approx([0.5, 0.1])
    assert filter_mask(objs, "purple", "cube") == [0.0, 0.0]  # an unknown word: probability 0


def _frequencies(logits: torch.Tensor, avail: torch.Tensor, tau: float, n: int = 1500) -> list[float]:
    gen = torch.Generator().manual_seed(1)
    counts = [0] * len(logits)
    for _ in range(n):
        counts[int(masked_gumbel_select(logits, avail, tau, gen).argmax())] += 1
    return [k / n for k in counts]


def test_gumbel_choice_follows_the_softmax_of_the_logits():
    four = torch.tensor([0.7, 0.1, 0.1, 0.1])  # (the noise's sign reversed would give 0.79 here)
    freq = _frequencies(four.log(), torch.ones(4, dtype=torch.bool), 1.0)
    assert freq == pytest.approx([0.7, 0.1, 0.1, 0.1], abs=0.04)  # 1500 draws: 3 standard deviations
    p = torch.tensor([0.6, 0.1, 0.3])
    # the hard choice is the gumbel-max trick: its distribution does not depend on the temperature
    masked = _frequencies(p.log(), torch.tensor([False, True, True]), 0.3)
    assert masked[0] == 0.0 and masked == pytest.approx([0.0, 0.25, 0.75], abs=0.04)


def test_hard_choice_is_one_hot_with_the_soft_gradient():
    logits = torch.tensor([0.5, 1.0, 0.2, 2.0], requires_grad=True)
    avail = torch.tensor([True, True, False, True])
    hard = masked_gumbel_select(logits, avail, 0.7, torch.Generator().manual_seed(3))
    soft = masked_gumbel_select(logits, avail, 0.7, torch.Generator().manual_seed(3), hard=False)
    assert sorted(hard.detach().tolist()) == pytest.approx([0.0, 0.0, 0.0, 1.0], abs=1e-6)
    assert int(hard.argmax()) == int(soft.argmax())
    assert soft[2].item() == 0.0 and soft.sum().item() == pytest.approx(1.0)
    assert 0.0 < soft.max().item() < 1.0 and (soft[avail] > 0).all()
    (g_hard,) = torch.autograd.grad(hard[1], logits)
    (g_soft,) = torch.autograd.grad(soft[1], logits)
    assert torch.allclose(g_hard, g_soft) and g_hard.abs().sum() > 0
    # a low temperature sharpens the relaxed sample towards the hard one
    cold = masked_gumbel_select(logits, avail, 0.01, torch.Generator().manual_seed(3), hard=False)
    assert cold.max().item() > soft.max().item() and cold.max().item() > 0.99


def test_uniform_draws_stay_inside_the_open_interval():
    # u clamped away from 0 and 1: even all-equal logits give finite noise, a valid choice
    out = masked_gumbel_select(torch.zeros(1000), torch.ones(1000, dtype=torch.bool), 1.0, hard=False)
    assert torch.isfinite(out).all() and out.sum().item() == pytest.approx(1.0)


def test_the_encoder_halves_the_crop_twice_and_rectifies():
    """16x16 crops are read at 16, 8 and 4 pixels (same padding), each map rectified; the hidden
    layer over the pooled features and the own-pixel statistics is rectified too."""
    torch.manual_seed(0)
    net = Grounder(GrounderConfig(colors=("red",), shapes=("cube",)))
    h = torch.cat([crop(), crop(rgb=(0.1, 0.2, 0.9))])
    rectified = []
    for layer in net.encoder:
        h = layer(h)
        if isinstance(layer, torch.nn.ReLU):
            assert (h >= 0).all()
            rectified.append(tuple(h.shape[1:]))
    assert rectified == [(32, 16, 16), (32, 8, 8), (64, 4, 4)]
    assert h.shape == (2, 64)
    f = net.head(torch.cat([h, own_stats(torch.cat([crop(), crop(rgb=(0.1, 0.2, 0.9))]))], dim=1))
    assert f.shape == (2, 64) and (f >= 0).all() and (f == 0).any()
