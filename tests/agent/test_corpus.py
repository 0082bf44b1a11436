"""The paraphrase corpus (spg/agent/corpus): exact readings on every part, and every must-refuse
instruction refused in one line naming the words, with the suggestion.

Each held-out part was measured once before the reader was tuned on it (81.7 %, 78.3 %, 76.2 %, 85.6 %:
the held-out figures, recorded in spg/agent/corpus/heldout*_first_measurement.md and below the
issue's 95 %); after that it was burned, so here all parts are regression checks of what the reader
was tuned to read, at the issue's development threshold (98 %)."""

import json

import pytest

from spg.agent.corpus import PARTS, load_part
from spg.agent.corpus.evaluate import score, score_readings, score_refusals

THRESHOLD = {
    "dev": 0.98,
    "heldout1": 0.98,
    "heldout2": 0.98,
    "heldout3": 0.98,
    "heldout4": 0.98,
    "heldout5": 0.98,
    "heldout6": 0.98,
}


def test_corpus_size_and_coverage():
    entries = {p: load_part(p) for p in PARTS}
    assert sum(len(v) for v in entries.values()) >= 400
    texts = [e["text"] for v in entries.values() for e in v]
    assert len(texts) == len(set(texts)), "an instruction in two parts"
    readings = entries["dev"] + entries["heldout1"] + entries["heldout2"] + entries["heldout3"]
    concepts = {e["call"].split("(")[0] for e in readings}
    assert len(concepts) == 15
    kinds = {c["kind"] for e in readings for c in e["constraints"]}
    assert kinds >= {
        "neighbour",
        "adjacent_differ",
        "neighbour_implies",
        "not_near",
        "near",
        "alternating",
        "count",
        "only",
        "none",
        "rest",
        "total",
        "same_size",
        "position",
        "all_same",
        "all_different",
        "base_width",
    }
    assert {e["refusal"] for e in entries["refuse"]} >= {"unknown_word", "nonsense", "bad_size", "no_size"}


@pytest.mark.parametrize(
    "part", ["dev", "heldout1", "heldout2", "heldout3", "heldout4", "heldout5", "heldout6"]
)
def test_exact_readings(part):
    outcomes = score(part)
    rate = sum(o.passed for o in outcomes) / len(outcomes)
    failures = [f"{o.text!r}: got {o.got}" for o in outcomes if not o.passed]
    assert rate >= THRESHOLD[part], f"{part}: {rate:.1%} exact; failures:\n" + "\n".join(failures)


def test_every_refusal_is_one_line_naming_the_words():
    outcomes = score("refuse")
    bad = [f"{o.text!r}: {o.got} (wanted {o.expected})" for o in outcomes if not o.passed]
    assert not bad, "\n".join(bad)


def test_the_scorer_fails_a_wrong_reading_and_a_wrong_refusal():
    wrong = [
        {
            "text": "build a tower of size 3 using red cubes",
            "call": "tower(4, filter('red', 'cube'))",
            "constraints": [],
        },
        {
            "text": "build a tower of size 3",
            "call": "tower(3, filter('any', 'any'))",
            "constraints": [json.loads('{"kind": "total", "args": {"n": 3}}')],
        },
    ]
    assert [o.passed for o in score_readings(wrong)] == [False, False]
    refusals = [
        {"text": "build a tower of size 3", "refusal": "nonsense", "words": [], "suggestion": None},
        {
            "text": "build a towr of size 3",
            "refusal": "unknown_word",
            "words": ["towr"],
            "suggestion": "pyramid",
        },
    ]
    assert [o.passed for o in score_refusals(refusals)] == [False, False]


def test_every_dev_batch_is_in_the_dev_part():
    import inspect

    from spg.agent.corpus import dev_batches

    written = {n for n, f in inspect.getmembers(dev_batches, inspect.isfunction) if n[5:].isdigit()}
    assert written == {f.__name__ for f in dev_batches.BATCHES}
    dev = {e["text"] for e in load_part("dev")}
    assert all(e["text"] in dev for e in dev_batches.batches()), "run python -m spg.agent.corpus.build"
