"""Benchmark a real language model on every LLM path: Sketch, the reader of `spg do`, the paper's
scene-graph baseline and the LLM proposer inside SPG, with and without constrained decoding.

It starts its own server (`spg llm serve --port 0`, extra spg[llm-local]) unless --llm-url is
given (then --llm-model too: any OpenAI-compatible endpoint, same protocol), and stops it at the end.

* Sketch: every instruction of Dataset I's demonstrations -> one call, read by spg.llm.sketch;
  valid = accepted by our validation, correct = the same sketch as our grammar parser reads.
* Reader: instructions (--instructions FILE: a corpus .jsonl with gold readings, or one a line;
  default: the instructions of the `spg do` tests; --limit N evenly spread) -> JSON, validated
  by spg.llm.reading; correct = the gold call and constraints (else our grammar reader's reading).
* Learning (--sections picks and orders the parts): the 15-concept curriculum of Dataset I with
  `--proposer llm-scene-graph` (the paper's GPT-4 baseline protocol) and `--proposer llm` (SPG's
  Generalize prompt); Sketch by our grammar so the rows measure program writing alone; planning
  with the analytic move_head (--analytic); then `spg eval` on Datasets I and III (lattice).

Writes the results (--out, default benchmarks/results/llm_local.json) that `spg eval --llm-rows`
and the report read, and prints the rows.

    .venv/bin/python benchmarks/bench_llm.py [--data DIR] [--quick] [--no-learning]
"""

from __future__ import annotations

import argparse
import dataclasses
import datetime
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections import Counter
from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from spg.concepts import CURRICULUM
from spg.core.errors import SpgError
from spg.core.files import write_text_atomic
from spg.llm.client import FREE, ChatClient, Decoding, LLMConfig, LLMError, Message
from spg.llm.serve import DEFAULT_CTX

HERE = Path(__file__).parent
DEFAULT_OUT = HERE / "results" / "llm_local.json"
MODEL_NAME = "Gemma 3 270M (local)"
TIMEOUT = 300.0  # seconds per call (--timeout): 2 shared cores can be slow on a long scene-graph prompt
# Instructions of the `spg do` tests (tests/agent, tests/cli, tests/llm), used when no corpus is given;
# the reader's few-shot examples are left out (the prompt shows their answers).
DEFAULT_INSTRUCTIONS = (
    "put up four blocks, one on the other, red and blue taking turns",
    "build a boundary of size 3 such that at least 3 blocks are yellow and at most 2 blocks are cubes",
    "build a column of size 3 using alternating green and white dice",
    "build a column that is as long as the existing column of blue lego",
    "build a pyramid of size 2 such that no red block is adjacent to a red block",
    "build a pyramid with a total of 9 blocks, no block has the same color as the block to its left",
    "build a row as long as the existing row of red cubes using green blocks",
    "build a row of size 3 such that adjacent blocks have different shapes",
    "build a row of size 3 where no red cube is adjacent to any green cubes",
    "build a row of size 4 so that each block has a different colour from the block to its right",
    "build a row of size 4 such that all blocks have the same color as the block to their left",
    "build a row of size 4 such that no block has the same shape as the block to its left",
    "build a row of size 5 such that no blue block touches a red block and exactly 2 blocks are red",
    "build a row of size 5 where at most one block is a cube",
    "build a row of size 5. no green block is next to a blue or yellow block. at least 2 blocks are green",
    "build a row of size 6 with blocks alternating between red, green and blue",
    "build a staircase of size 3 of total 10 blocks",
    "build a staircase of size 3 using alternating cubes and dice",
    "build a staircase of total 6 blocks",
    "build a tower of blue lego as tall as the existing tower of yellow lego",
    "build a tower of size 3 and the rest red",
    "build a tower of size 3 such that every block below a green block is yellow",
    "build a tower of size 3 such that exactly 2 blocks are teal",
    "build a tower of size 3 using red dice",
)


@dataclass(frozen=True)
class TimedClient(ChatClient):
    """A ChatClient that records the seconds of every call; with `failures`, a call the server does
    not answer (time-out, HTTP error) is recorded there and answers "" (refused by validation), so
    one slow concept does not end the curriculum."""

    seconds: list[float] = field(default_factory=list, compare=False)
    failures: list[str] | None = field(default=None, compare=False)
    texts: list[str] = field(default_factory=list, compare=False)  # every answer's first 400 characters
    prompt_tokens: list[int | None] = field(default_factory=list, compare=False)  # per answered call

    def _exchange(self, payload: Any) -> Any:
        data = super()._exchange(payload)
        usage = data.get("usage") if isinstance(data, dict) else None
        tokens = usage.get("prompt_tokens") if isinstance(usage, dict) else None
        self.prompt_tokens.append(tokens if isinstance(tokens, int) else None)
        return data

    def complete(self, messages: Sequence[Message], decoding: Decoding = FREE) -> str:
        t = time.perf_counter()
        try:
            text = super().complete(messages, decoding)
            self.texts.append(text[:400])
            return text
        except LLMError as err:
            if self.failures is None:
                raise
            self.failures.append(_reason(err))
            return ""
        finally:
            self.seconds.append(time.perf_counter() - t)


def _timing(seconds: Sequence[float]) -> dict[str, object]:
    if not seconds:
        return {"calls": 0}
    return {
        "calls": len(seconds),
        "mean_s": round(statistics.fmean(seconds), 3),
        "median_s": round(statistics.median(seconds), 3),
        "max_s": round(max(seconds), 3),
        "total_s": round(sum(seconds), 2),
    }


def _reason(err: Exception) -> str:
    """A refusal's reason with the instruction left out (so equal reasons count together)."""
    text = str(err)
    return text.split(": ", 1)[1][:90] if ": " in text else text[:90]


def measure(
    name: str, items: Sequence[str], ask: Callable[[str], object], reference: Callable[[str], object | None]
) -> dict[str, object]:
    """valid / correct / refusal reasons of `ask` over `items` (reference None: correctness unknown)."""
    valid = correct = judged = 0
    reasons: Counter[str] = Counter()
    examples: list[dict[str, object]] = []
    for text in items:
        ref = reference(text)
        try:
            got = ask(text)
        except SpgError as err:
            reasons[_reason(err)] += 1
            examples.append({"instruction": text, "refused": str(err)[:300]})
            continue
        valid += 1
        if ref is not None:
            judged += 1
            correct += got == ref
        examples.append(
            {"instruction": text, "answer": str(got), "correct": None if ref is None else got == ref}
        )
    return {
        "what": name,
        "n": len(items),
        "valid": valid,
        "valid_rate": round(valid / max(len(items), 1), 3),
        "judged": judged,
        "correct": correct,
        "accuracy": round(correct / judged, 3) if judged else None,
        "refusals": dict(reasons.most_common()),
        "answers": examples,
    }


def sketch_rows(url: str, model: str, instructions: Sequence[str]) -> dict[str, object]:
    from spg.llm.sketch import llm_sketch
    from spg.sketch import parse_instruction

    out: dict[str, object] = {}
    for mode in ("on", "off"):
        client = TimedClient(LLMConfig(url, model, timeout=TIMEOUT, constrain=mode))

        def ask(text: str, client: TimedClient = client) -> object:
            return llm_sketch(client, text)

        row = measure(f"sketch, constrain={mode}", instructions, ask, parse_instruction)
        row["time"] = _timing(client.seconds)
        out["constrained" if mode == "on" else "free"] = row
        print(_line(row), flush=True)
    return out


def _normal(call: str, constraints: object) -> str:
    """A reading as comparable text: its call and its constraints in RESULT.json's shape."""
    return json.dumps({"call": call, "constraints": constraints}, sort_keys=True)


def _reading_text(reading: Any) -> str:
    return _normal(
        reading.sketch.call_text(), [{"kind": c.kind, "args": c.args()} for c in reading.constraints]
    )


def _grammar_reading(text: str) -> str | None:
    from spg.agent.reading import read_instruction

    try:
        return _reading_text(read_instruction(text))
    except SpgError:
        return None


def reader_rows(
    url: str, model: str, items: Sequence[tuple[str, str | None]], save: Callable[[dict[str, object]], None]
) -> dict[str, object]:
    """The LLM reader over (instruction, gold reading or None: our grammar reader's), each instruction
    asked constrained then free (the second call finds the prompt evaluated); `save(rows)` after
    every 10 instructions, so a run cut short keeps what it measured."""
    from spg.llm.reading import llm_read

    gold = dict(items)
    clients = {m: TimedClient(LLMConfig(url, model, timeout=TIMEOUT, constrain=m)) for m in ("on", "off")}

    def reference(text: str) -> object | None:
        return gold[text] if gold[text] is not None else _grammar_reading(text)

    parts: dict[str, list[dict[str, object]]] = {"on": [], "off": []}
    out: dict[str, object] = {}
    texts = [t for t, _ in items]
    for k, text in enumerate(texts, 1):
        for mode, client in clients.items():

            def ask(text: str, client: TimedClient = client) -> object:
                return _reading_text(llm_read(client, text))

            parts[mode].append(measure(f"reader, constrain={mode}", [text], ask, reference))
        if k % 10 == 0 or k == len(texts):
            for mode, client in clients.items():
                row = merged(parts[mode])
                row["structure_correct"] = structure_correct(row, reference)
                row["time"] = _timing(client.seconds)
                out["constrained" if mode == "on" else "free"] = row
            save(out)
    for done in out.values():
        assert isinstance(done, dict)
        print(_line(done), flush=True)
    return out


def structure_correct(row: dict[str, object], reference: Callable[[str], object | None]) -> int:
    """Answers of a reader row whose structure (the call: concept, sizes, colour, shape) is the
    reference's, whatever their constraints."""
    answers = row["answers"]
    assert isinstance(answers, list)
    hits = 0
    for a in answers:
        ref = reference(a["instruction"])
        if "answer" in a and isinstance(ref, str):
            hits += json.loads(a["answer"])["call"] == json.loads(ref)["call"]
    return hits


def merged(rows: Sequence[dict[str, object]]) -> dict[str, object]:
    """`measure` rows of consecutive items as one row."""
    n = sum(int(str(r["n"])) for r in rows)
    valid = sum(int(str(r["valid"])) for r in rows)
    judged = sum(int(str(r["judged"])) for r in rows)
    correct = sum(int(str(r["correct"])) for r in rows)
    reasons: Counter[str] = Counter()
    answers: list[object] = []
    for r in rows:
        refusals, said = r["refusals"], r["answers"]
        assert isinstance(refusals, dict) and isinstance(said, list)
        reasons.update(refusals)
        answers.extend(said)
    return {
        "what": rows[0]["what"],
        "n": n,
        "valid": valid,
        "valid_rate": round(valid / max(n, 1), 3),
        "judged": judged,
        "correct": correct,
        "accuracy": round(correct / judged, 3) if judged else None,
        "refusals": dict(reasons.most_common()),
        "answers": answers,
    }


def reader_items(path: Path | None, limit: int) -> list[tuple[str, str | None]]:
    """(instruction, gold) pairs: a corpus .jsonl (text, call, constraints; refusal entries left out),
    a text file (one instruction a line, gold by our grammar reader), or the built-in list."""
    if path is None:
        items: list[tuple[str, str | None]] = [(t, None) for t in DEFAULT_INSTRUCTIONS]
    elif path.suffix == ".jsonl":
        rows = [json.loads(ln) for ln in path.read_text().splitlines() if ln.strip()]
        items = [(r["text"], _normal(r["call"], r["constraints"])) for r in rows if "call" in r]
    else:
        items = [(ln.strip(), None) for ln in path.read_text().splitlines() if ln.strip()]
    if limit and len(items) > limit:
        step = len(items) / limit
        items = [items[int(i * step)] for i in range(limit)]
    return items


def _line(row: dict[str, object]) -> str:
    t = row["time"]
    assert isinstance(t, dict)
    return (
        f"{row['what']:28s} valid {row['valid']}/{row['n']}  correct {row['correct']}/{row['judged']}  "
        f"{t.get('mean_s', 0):.2f} s/call  refusals {row['refusals']}"
    )


def learning_rows(
    url: str,
    model: str,
    data: Path,
    proposer: str,
    work: Path,
    concepts: tuple[str, ...],
    timeout: float = TIMEOUT,
    save: Callable[[dict[str, object]], None] = lambda row: None,
) -> dict[str, object]:
    """Curriculum with the LLM proposer (grammar Sketch, analytic planning), then eval on I and III.

    Every concept's calls (seconds, prompt tokens) are recorded under `per_concept`; `save(row)` after
    each concept (the row so far, without the eval), so a run cut short keeps what it measured."""
    from spg.cli.options import LEARN_DEFAULTS, plan_config
    from spg.eval.evaluate import evaluate
    from spg.eval.results import EvalConfig
    from spg.library import load_library
    from spg.library.curriculum import CurriculumConfig, run_curriculum
    from spg.library.learner import LearnConfig
    from spg.llm.proposer import LLMProposer, SceneGraphProposer
    from spg.plan.variants import DEFAULT_VARIANT

    failures: list[str] = []
    client = TimedClient(LLMConfig(url, model, timeout=timeout), failures=failures)
    refusals: list[str] = []

    def log(message: str) -> None:
        refusals.append(message)

    kind = SceneGraphProposer if proposer == "llm-scene-graph" else LLMProposer
    cfg = LearnConfig(
        plan=plan_config(DEFAULT_VARIANT, LEARN_DEFAULTS.plan.expansions, analytic=True),
        proposer=kind(client, 1, log),
        proposer_name=proposer,
        llm_model=model,
    )
    lib_path = work / f"lib_{proposer}.json"
    per_concept: list[dict[str, object]] = []

    def step(rec: Any, i: int, n: int) -> None:
        done = sum(int(str(c["calls"])) for c in per_concept)
        secs, toks = client.seconds[done:], client.prompt_tokens[done:]
        per_concept.append(
            {
                "concept": rec.concept,
                "ok": rec.ok,
                "seconds": round(rec.seconds, 1),
                "calls": len(secs),
                "call_seconds": [round(x, 1) for x in secs],
                "prompt_tokens": toks,
            }
        )
        print(f"  {proposer:16s} {i}/{n} {rec.concept:20s} {rec.seconds:7.1f} s, calls {secs}, prompt {toks}")
        save({"proposer": proposer, "partial": True, "per_concept": per_concept, "no_answer": failures})

    t0 = time.perf_counter()
    report = run_curriculum(data, "I", lib_path, CurriculumConfig(learn=cfg, concepts=concepts), step)
    learn_s = time.perf_counter() - t0
    for r in report.records:
        print(
            f"  {proposer:16s} {r.concept:20s} {'ok' if r.ok else 'failed'} {r.seconds:6.1f} s {r.message[:90]}"
        )
    t1 = time.perf_counter()
    ev = evaluate(
        load_library(lib_path), ["I", "III"], EvalConfig(physics=False, concepts=concepts), progress=False
    )
    eval_s = time.perf_counter() - t1
    reasons = Counter(m.split("(never run): ", 1)[-1][:90] for m in refusals)
    answers = len(client.seconds)
    return {
        "proposer": proposer,
        "concept_names": list(concepts),
        "sketch": "grammar",
        "planning": "analytic move_head",
        "execution": "lattice",
        "learned": sum(r.ok for r in report.records),
        "concepts": len(report.records),
        "records": [dataclasses.asdict(r) for r in report.records],
        "answers": answers,
        "refused": len(refusals),
        "no_answer": dict(Counter(failures)),
        "answer_texts": client.texts,  # calls the server did not answer (each also refused: "")
        "valid_rate": round((answers - len(refusals)) / answers, 3) if answers else None,
        "refusals": dict(reasons.most_common()),
        "time": _timing(client.seconds),
        "per_concept": per_concept,
        "seconds_per_concept": round(learn_s / max(len(report.records), 1), 2),
        "learn_seconds": round(learn_s, 1),
        "eval_seconds": round(eval_s, 1),
        "summaries": [s.to_json() for s in ev.summaries],
    }


def dataset_instructions(data: Path, quick: bool) -> list[str]:
    files = sorted((data / "I").glob("*/*/demo.json"))
    if quick:
        files = files[::3]  # one demonstration per concept
    return [json.loads(f.read_text())["instruction"] for f in files]


@contextmanager
def server(args: argparse.Namespace) -> Iterator[tuple[str, str, float]]:
    if args.llm_url:
        yield args.llm_url, args.llm_model, 0.0
        return
    from spg.llm.local_server import LocalServer

    with LocalServer(args.model, startup_timeout=300, threads=args.threads, ctx=args.ctx) as srv:
        yield srv.url, srv.model, srv.startup_seconds


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--data", type=Path, help="datasets folder (default: generate Dataset I in a temp folder)"
    )
    ap.add_argument("--instructions", type=Path, help="reader instructions: a corpus .jsonl or one a line")
    ap.add_argument(
        "--limit", type=int, default=30, help="at most this many reader instructions (evenly spread)"
    )
    ap.add_argument("--out", type=Path, default=DEFAULT_OUT)
    ap.add_argument("--model", default="gemma3-270m")
    ap.add_argument(
        "--threads",
        type=int,
        default=1,
        help="llama.cpp threads of the local server (default 1: on 2 shared cores two threads were 2x slower)",
    )
    ap.add_argument(
        "--ctx", type=int, default=0, help="context tokens of the local server (default: spg llm serve's)"
    )
    ap.add_argument("--timeout", type=float, default=TIMEOUT, help="seconds to wait for one answer")
    ap.add_argument(
        "--update",
        action="store_true",
        help="replace only the measured sections of an existing --out file (each keeps its own run)",
    )
    ap.add_argument("--llm-url", help="an OpenAI-compatible endpoint instead of the local server")
    ap.add_argument("--llm-model", default="", help="its model name")
    ap.add_argument("--model-name", default=MODEL_NAME, help="how the rows name the model")
    ap.add_argument("--quick", action="store_true", help="one sketch instruction per concept")
    ap.add_argument("--sketch-limit", type=int, default=0, help="at most this many sketch instructions")
    ap.add_argument(
        "--concepts", default="", help="learn only these concepts, e.g. tower,row (default: all 15)"
    )
    ap.add_argument(
        "--sections", default="learning,sketch,reader", help="what to measure, in this order (default: all)"
    )
    args = ap.parse_args()
    try:
        import llama_cpp  # noqa: F401
    except ImportError:
        if not args.llm_url:
            print("bench_llm: skipped (pip install 'spg[llm-local]', or give --llm-url)")
            return
    with tempfile.TemporaryDirectory() as tmp:
        work = Path(tmp)
        data = args.data
        if data is None:
            data = work / "data"
            subprocess.run(
                [sys.executable, "-c", "from spg.cli.main import run; run()", "demos", "datasets"]
                + ["--out", str(data), "--which", "I", "--no-images"],
                check=True,
            )
        sketch_texts = dataset_instructions(data, args.quick)
        if args.sketch_limit and len(sketch_texts) > args.sketch_limit:
            step = len(sketch_texts) / args.sketch_limit
            sketch_texts = [sketch_texts[int(i * step)] for i in range(args.sketch_limit)]
        concepts = tuple(c for c in args.concepts.split(",") if c) or CURRICULUM
        reader_texts = reader_items(args.instructions, args.limit)
        sections = [x for x in args.sections.split(",") if x]
        results = previous_results(args.out, args.model_name) if args.update else {}
        run: dict[str, object] = {
            "date": datetime.datetime.now(datetime.UTC).strftime("%Y-%m-%d %H:%M UTC"),
            "command": " ".join(["benchmarks/bench_llm.py", *sys.argv[1:]]),
            "threads": None if args.llm_url else args.threads,
            "ctx": None if args.llm_url else (args.ctx or DEFAULT_CTX),
            "timeout_s": args.timeout,
            "load_average_at_start": [round(x, 1) for x in os.getloadavg()],
        }
        results.update({"model": args.model_name, **run})
        runs = results.setdefault("runs", {})
        assert isinstance(runs, dict)
        for section in sections:
            runs[section] = run  # which run measured each section (--update keeps the others' runs)
        if "reader" in sections:
            results["instructions_source"] = str(args.instructions) if args.instructions else "built-in"

        def write() -> None:
            run["load_average_at_end"] = [round(x, 1) for x in os.getloadavg()]
            results["load_average_at_end"] = run["load_average_at_end"]
            write_text_atomic(args.out, json.dumps(results, indent=1) + "\n")

        with server(args) as (url, model, startup):
            results["model_id"] = model
            run["server_startup_seconds"] = results["server_startup_seconds"] = round(startup, 1)
            print(f"server {url} model {model} (up in {startup:.1f} s)", flush=True)
            for section in sections:  # the results file is rewritten after each section
                if section == "learning":
                    learning: dict[str, object] = {}
                    results["learning"] = learning
                    for p in ("llm-scene-graph", "llm"):

                        def partial(
                            row: dict[str, object], p: str = p, learning: dict[str, object] = learning
                        ) -> None:
                            learning[p] = row
                            write()

                        learning[p] = learning_rows(
                            url, model, data, p, work, concepts, args.timeout, partial
                        )
                        write()
                elif section == "sketch":
                    results["sketch"] = sketch_rows(url, model, sketch_texts)
                elif section == "reader":

                    def save(rows: dict[str, object]) -> None:
                        results["reader"] = rows
                        write()

                    results["reader"] = reader_rows(url, model, reader_texts, save)
                write()
    write()
    print(f"wrote {args.out}")
    _print_learning(results)


def previous_results(path: Path, model_name: str) -> dict[str, Any]:
    """The results file to update (--update): its sections, each with the run that measured it (an
    older file's top-level date and command); an empty dict when there is none. A file of another
    model is refused: one file holds one model's rows."""
    if not path.is_file():
        return {}
    data = json.loads(path.read_text(encoding="utf-8"))
    if not isinstance(data, dict):
        raise SystemExit(f"bench_llm: {path}: not a results object")
    if data.get("model") != model_name:
        raise SystemExit(f"bench_llm: {path}: field model is {data.get('model')!r}, not {model_name!r}")
    runs = data.setdefault("runs", {})
    old = {
        k: data.get(k) for k in ("date", "command", "threads", "load_average_at_start", "load_average_at_end")
    }
    for section in ("learning", "sketch", "reader"):
        if section in data and section not in runs:
            runs[section] = {**old, "ctx": 8192, "server_startup_seconds": data.get("server_startup_seconds")}
    return data


def _print_learning(results: dict[str, object]) -> None:
    learning = results.get("learning")
    if not isinstance(learning, dict):
        return
    for proposer, row in learning.items():
        print(
            f"{proposer:16s} learned {row['learned']}/{row['concepts']}; answers {row['answers']}, "
            f"refused {row['refused']} {row['refusals']}; {row['time'].get('mean_s', 0)} s/call; "
            f"{row['seconds_per_concept']} s/concept"
        )
        for s in row["summaries"]:
            print(f"    {s['dataset']:4s} {s['kind']:8s} acc {s['accuracy']} iou {s['iou']['mean']}")


if __name__ == "__main__":
    main()
