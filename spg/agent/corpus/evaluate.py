"""Read the corpus with `spg do`'s reader and score it: exact readings (call and constraints) and refusals.

    python -m spg.agent.corpus.evaluate [--part dev|heldout1|...|heldout5|refuse] [--failures] [--markdown]

A reading is exact when its grounded call (sizes from a total or base width solved by executing
the paper's programs, spg.agent.slot_assignment.resolve_sizes) equals the entry's and its constraints
are the entry's (same kinds and arguments, in any order). A refusal passes when the reader (or
the size resolution) refuses with one line that holds every expected word, the expected kind,
and the expected suggestion after "did you mean".
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from dataclasses import dataclass
from importlib import resources

from spg.agent.corpus import PARTS, load_part
from spg.agent.corpus.entries import Json


@dataclass(frozen=True)
class Outcome:
    """One entry's result: whether it passed, what was read (or the refusal), and the reading time (s)."""

    text: str
    passed: bool
    got: str
    expected: str
    seconds: float


def _reading_json(text: str) -> tuple[str, list[Json]]:
    """(call, constraints) of an instruction as the corpus writes them; raises the refusal."""
    from spg.agent.constraints import SameSizeAs, constraint_json
    from spg.agent.reading import read_instruction
    from spg.agent.slot_assignment import resolve_sizes
    from spg.concepts import paper_concepts
    from spg.ground.demonstration import TaskSpec

    reading = read_instruction(text, allow_new=False)
    concepts = paper_concepts()
    if any(isinstance(c, SameSizeAs) for c in reading.constraints) or reading.concept not in concepts:
        size = "None" if not reading.sketch.sizes else ", ".join(map(str, reading.sketch.sizes))
        s = reading.sketch
        call = f"{reading.concept}({size}, filter('{s.color}', '{s.shape}'))"
    else:
        sizes, _ = resolve_sizes(reading, concepts, [], 0.05)
        call = TaskSpec(reading.concept, sizes, reading.sketch.color, reading.sketch.shape).call_text()
    cons = []
    for c in reading.constraints:
        d = constraint_json(c)
        cons.append({"kind": d["kind"], "args": d["args"]})
    return call, cons


def _key(cons: list[Json]) -> list[str]:
    return sorted(json.dumps(c, sort_keys=True) for c in cons)


def score_readings(entries: list[Json]) -> list[Outcome]:
    """Read every entry and compare with its expected reading."""
    from spg.core.errors import SpgError

    out = []
    for e in entries:
        want = f"{e['call']} {json.dumps(e['constraints'])}"
        t0 = time.perf_counter()
        try:
            call, cons = _reading_json(str(e["text"]))
        except SpgError as err:
            out.append(Outcome(str(e["text"]), False, f"refused: {err}", want, time.perf_counter() - t0))
            continue
        dt = time.perf_counter() - t0
        expected_cons = e["constraints"]
        assert isinstance(expected_cons, list)
        ok = call == e["call"] and _key(cons) == _key(expected_cons)
        out.append(Outcome(str(e["text"]), ok, f"{call} {json.dumps(cons)}", want, dt))
    return out


def score_refusals(entries: list[Json]) -> list[Outcome]:
    """Check every must-refuse entry is refused in one line naming the words, with the suggestion."""
    from spg.agent.reading import InstructionError
    from spg.core.errors import CannotBeDoneError

    out = []
    for e in entries:
        words = e["words"]
        assert isinstance(words, list)
        want = f"{e['refusal']}: {words} / {e['suggestion']}"
        t0 = time.perf_counter()
        try:
            got = _reading_json(str(e["text"]))
        except InstructionError as err:
            msg, kind = str(err), err.kind
        except CannotBeDoneError as err:
            msg, kind = str(err), "bad_size"
        else:
            out.append(Outcome(str(e["text"]), False, f"read as {got[0]}", want, time.perf_counter() - t0))
            continue
        dt = time.perf_counter() - t0
        low = msg.lower()
        ok = "\n" not in msg and kind == e["refusal"] and all(str(w).lower() in low for w in words)
        if e["suggestion"]:
            ok = (
                ok
                and "did you mean" in low
                and str(e["suggestion"]).lower() in low.split("did you mean", 1)[1]
            )
        out.append(Outcome(str(e["text"]), ok, f"{kind}: {msg}", want, dt))
    return out


def score(part: str) -> list[Outcome]:
    """Score one part of the corpus."""
    entries = load_part(part)
    return score_refusals(entries) if part == "refuse" else score_readings(entries)


# Each held-out part's one measurement, before it was burned (heldoutN_first_measurement.md): the
# held-out figures of this reader. Each part was written and committed before the reader changes
# that followed the previous part's measurement.
FIRST_MEASUREMENT: dict[str, tuple[int, int]] = {
    "heldout1": (143, 175),
    "heldout2": (123, 157),
    "heldout3": (80, 105),
    "heldout4": (143, 167),
    "heldout5": (212, 252),
    "heldout6": (236, 239),
}
# The newest blind part: measured once on the reader as it stands, and not tuned on since, so its
# figure is this reader's held-out figure (the older parts measured earlier readers).
LATEST_BLIND = "heldout6"
_WHAT = {
    "dev": "development part (tuned on)",
    "heldout1": "first held-out part (burned: tuned on after its one measurement)",
    "heldout2": "second held-out part (burned: tuned on after its one measurement)",
    "heldout3": "third held-out part (burned: tuned on after its one measurement)",
    "heldout4": "fourth held-out part, written blind to the reader (burned: tuned on after its one measurement)",
    "heldout5": "fifth held-out part, written blind to the reader (burned: tuned on after its one measurement)",
    "heldout6": "sixth held-out part, written blind to the reader, measured once and not tuned on",
    "refuse": "must-refuse part",
}


def summary_lines() -> tuple[list[str], dict[str, object]]:
    """The corpus scores and a table of every failure, as report lines and as data."""
    lines = [
        "Reading everyday instructions: the paraphrase corpus (spg/agent/corpus), read by `spg do`'s reader:"
    ]
    data: dict[str, object] = {}
    failures: list[tuple[str, Outcome]] = []
    for part in PARTS:
        outcomes = score(part)
        ok = sum(o.passed for o in outcomes)
        what = "refused as expected" if part == "refuse" else "read exactly (call and constraints)"
        lines.append(
            f"   {part}, {_WHAT.get(part, part)}: {ok}/{len(outcomes)} {what} = {100 * ok / len(outcomes):.1f} %"
        )
        data[part] = {"passed": ok, "total": len(outcomes)}
        if part in FIRST_MEASUREMENT:
            first, n = FIRST_MEASUREMENT[part]
            lines.append(
                f"      (its one measurement before it was burned: {first}/{n} = {100 * first / n:.1f} %)"
            )
            data[part] = {
                "passed": ok,
                "total": len(outcomes),
                "first_measurement": {"passed": first, "total": n},
            }
        failures += [(part, o) for o in outcomes if not o.passed]
    once = list(FIRST_MEASUREMENT.values())
    ok_first, n_first = sum(a for a, _ in once), sum(b for _, b in once)
    lines.append(
        f"   held-out (each part's one measurement before it was tuned on, pooled): {ok_first}/{n_first} = "
        f"{100 * ok_first / n_first:.1f} % exact; failures: spg/agent/corpus/heldout*_first_measurement.md"
    )
    data["heldout_first_measurements"] = {"passed": ok_first, "total": n_first}
    latest_ok, latest_n = FIRST_MEASUREMENT[LATEST_BLIND]
    lines.append(
        f"   held-out figure of this reader ({LATEST_BLIND}, written blind to it, measured once, not tuned on): "
        f"{latest_ok}/{latest_n} = {100 * latest_ok / latest_n:.1f} % exact"
    )
    data["heldout_latest"] = {"part": LATEST_BLIND, "passed": latest_ok, "total": latest_n}
    lines += ["", "   The held-out failures at each part's one measurement:", ""]
    lines += ["   | part | instruction | read as | expected |", "   |---|---|---|---|"]
    for part in ("heldout1", "heldout2", "heldout3"):
        md = resources.files("spg.agent.corpus").joinpath(f"{part}_first_measurement.md").read_text()
        rows = [r for r in md.splitlines() if r.startswith("| ") and not r.startswith("| instruction")]
        lines += [f"   | {part} |{r[1:]}" for r in rows]
    if failures:
        lines += [
            "",
            "   Failures now:",
            "",
            "   | part | instruction | read as | expected |",
            "   |---|---|---|---|",
        ]
        lines += [f"   | {p} | {o.text} | {o.got} | {o.expected} |" for p, o in failures]
    data["failures"] = [
        {"part": p, "text": o.text, "got": o.got, "expected": o.expected} for p, o in failures
    ]
    return lines, data


def main() -> None:
    """Print the scores (and the failures with --failures)."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--part", action="append", default=[])
    ap.add_argument("--failures", action="store_true")
    ap.add_argument("--markdown", action="store_true", help="print the report lines (scores, failures table)")
    args = ap.parse_args()
    if args.markdown:
        print("\n".join(summary_lines()[0]))
        return
    for part in args.part or list(PARTS):
        outcomes = score(part)
        ok = sum(o.passed for o in outcomes)
        ms = statistics.median(o.seconds for o in outcomes) * 1000
        print(
            f"{part}: {ok}/{len(outcomes)} = {100 * ok / len(outcomes):.1f} % (median {ms:.1f} ms per entry)"
        )
        if args.failures:
            for o in outcomes:
                if not o.passed:
                    print(f"  FAIL {o.text!r}\n    got:  {o.got}\n    want: {o.expected}")


if __name__ == "__main__":
    main()
