"""Benchmark `spg do`: cold process and warm, per stage; the reader on the corpus; Z3 at scale.

Prints
1. cold processes (median of --cold runs, interleaved so they share the machine's load):
   `spg do "build a tower of size 3 using red cubes" --library LIB --out R.json` (teleport
   executor), `spg --help`, and the baselines measured in the same run: a Python process that
   imports PyBullet and connects (DIRECT), one that imports typer, and an empty one; targets:
   `spg do` <= 1.5 s, `spg --help` <= 0.3 s (the issue's, on 2 idle cores);
2. the same instruction warm, per stage (read, ground, of which Z3, execute, check), in this
   process, and through the studio's warm path (`Studio.run`, as POST /api/run answers it);
3. the reader on every instruction of the corpus (spg/agent/corpus): median and max ms
   (target: <= 20 ms);
4. per paper example (paper §5, Q4), the stage times, and Z3's time on the λ1 constraints over
   staircases of 28 and 36 blocks in a 100-block scene (target: under 100 ms for about 30 blocks).

    .venv/bin/python benchmarks/bench_do.py [--cold 5] [--repeats 5]
"""

from __future__ import annotations

import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from rich.console import Console
from rich.table import Table

INSTRUCTION = "build a tower of size 3 using red cubes"


def _wall(cmd: list[str], cwd: Path) -> float:
    """Wall time of one process (s); it must succeed."""
    t0 = time.perf_counter()
    subprocess.run(cmd, cwd=cwd, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    return time.perf_counter() - t0


def _library(folder: Path) -> Path:
    """A library file holding the paper's 15 programs."""
    from spg.concepts import paper_concepts_source
    from spg.library import Provenance, add_program, load_library, save_library

    lib_path = folder / "lib.json"
    lib = add_program(load_library(lib_path, missing_ok=True), paper_concepts_source(), "paper", Provenance())
    save_library(lib, lib_path)
    return lib_path


def cold_table(runs: int, folder: Path) -> Table:
    """Cold processes, interleaved, median of `runs`."""
    py = sys.executable
    spg = [py, "-c", "from spg.cli.main import run; run()"]
    lib = _library(folder)
    cases = {
        "spg do (teleport)": [
            *spg,
            "do",
            INSTRUCTION,
            "--library",
            str(lib),
            "--out",
            str(folder / "R.json"),
        ],
        "spg --help": [*spg, "--help"],
        "baseline: python, import pybullet, connect": [
            py,
            "-c",
            "import pybullet as p; p.connect(p.DIRECT)",
        ],
        "baseline: python, import typer": [py, "-c", "import typer"],
        "baseline: empty python": [py, "-c", "pass"],
    }
    times: dict[str, list[float]] = {k: [] for k in cases}
    for _ in range(runs):
        for name, cmd in cases.items():
            times[name].append(_wall(cmd, folder))
    table = Table(title=f"cold processes, median of {runs} (interleaved), load {os.getloadavg()[0]:.1f}")
    for col in ("process", "median s", "min s", "max s", "÷ pybullet baseline"):
        table.add_column(col, justify="right")
    base = statistics.median(times["baseline: python, import pybullet, connect"])
    for name, ts in times.items():
        med = statistics.median(ts)
        table.add_row(name, f"{med:.2f}", f"{min(ts):.2f}", f"{max(ts):.2f}", f"{med / base:.1f}")
    return table


def warm_table(repeats: int, folder: Path) -> Table:
    """The instruction warm in this process, per stage, and through the studio's warm path."""
    from spg.agent.agent import do_instruction
    from spg.concepts import paper_concepts
    from spg.studio.api import Studio, StudioConfig

    concepts = paper_concepts()
    do_instruction(INSTRUCTION, concepts, seed=0)  # warm: imports, grammars, PyBullet's first connect
    stages: dict[str, list[float]] = {
        k: [] for k in ("parse", "ground", "solve", "execute", "check", "total")
    }
    for i in range(repeats):
        t0 = time.perf_counter()
        out = do_instruction(INSTRUCTION, concepts, seed=i)
        stages["total"].append(time.perf_counter() - t0)
        for k in ("parse", "ground", "solve", "execute", "check"):
            stages[k].append(out.timings[k])
    studio = Studio(StudioConfig(folder / "studio", _library(folder)))
    studio.run({"instruction": INSTRUCTION, "seed": 0})
    studio_times = []
    for i in range(repeats):
        t0 = time.perf_counter()
        studio.run({"instruction": INSTRUCTION, "seed": i})
        studio_times.append(time.perf_counter() - t0)
    table = Table(title=f'warm, "{INSTRUCTION}", median of {repeats}')
    table.add_column("stage")
    table.add_column("median ms", justify="right")
    for k, ts in stages.items():
        table.add_row(f"do_instruction: {k}", f"{statistics.median(ts) * 1000:.1f}")
    table.add_row("studio warm path (Studio.run)", f"{statistics.median(studio_times) * 1000:.1f}")
    return table


def reading_table() -> Table:
    """The reader on every corpus instruction (warm process; the first reading is reported apart)."""
    from spg.agent.corpus import PARTS, load_part
    from spg.agent.reading import InstructionError, read_instruction

    t0 = time.perf_counter()
    read_instruction(INSTRUCTION)
    first = time.perf_counter() - t0
    fresh = _fresh_process_reading()
    table = Table(
        title=f"reading (first reading in this process: {first * 1000:.1f} ms; in a fresh process, "
        f"after importing the reader: {fresh})"
    )
    for col in ("part", "instructions", "median ms", "max ms"):
        table.add_column(col, justify="right")
    for part in PARTS:
        times = []
        for e in load_part(part):
            t0 = time.perf_counter()
            try:
                read_instruction(str(e["text"]), allow_new=False)
            except InstructionError:
                pass
            times.append((time.perf_counter() - t0) * 1000)
        table.add_row(part, str(len(times)), f"{statistics.median(times):.2f}", f"{max(times):.1f}")
    return table


_FRESH = """
import time
t0 = time.perf_counter()
from spg.agent.reading import InstructionError, read_instruction
t1 = time.perf_counter()
read_instruction("build a tower of size 3 using red cubes")
t2 = time.perf_counter()
try:
    read_instruction("build a tower of size 3 and frobnicate it", allow_new=False)
except InstructionError:
    pass
t3 = time.perf_counter()
print(f"import {(t1 - t0) * 1000:.0f} ms, first reading {(t2 - t1) * 1000:.1f} ms, "
      f"first refusal {(t3 - t2) * 1000:.1f} ms")
"""


def _fresh_process_reading() -> str:
    """The reader's import, first reading and first refusal in a fresh process (a refusal once
    loaded the lark grammars: ~200 ms)."""
    out = subprocess.run([sys.executable, "-c", _FRESH], capture_output=True, text=True, check=True)
    return out.stdout.strip()


def paper_tables(repeats: int) -> tuple[Table, Table]:
    """The paper's three instructions per stage, and Z3 at scale."""
    from spg.agent.agent import do_instruction
    from spg.agent.find_size import SceneBlock
    from spg.agent.reading import read_instruction
    from spg.agent.slots import concept_slots
    from spg.agent.solver import solve
    from spg.concepts import paper_concepts
    from spg.pipeline.sections.instruction_following import PAPER_EXAMPLES

    concepts = paper_concepts()
    table = Table(title="spg do on the paper's instructions (PyBullet execution)")
    for col in (
        "example",
        "parse ms",
        "ground ms",
        "of which Z3 ms",
        "execute s",
        "check ms",
        "blocks",
        "checks",
    ):
        table.add_column(col, justify="right")
    for i, text in enumerate(PAPER_EXAMPLES, start=1):
        out = do_instruction(text, concepts, seed=i)
        t = out.timings
        ok = sum(c.satisfied for c in out.checks)
        table.add_row(
            f"λ{i}",
            f"{t['parse'] * 1000:.1f}",
            f"{t['ground'] * 1000:.0f}",
            f"{t['solve'] * 1000:.0f}",
            f"{t['execute']:.2f}",
            f"{t['check'] * 1000:.0f}",
            str(len(out.execution.placements)),
            f"{ok}/{len(out.checks)}",
        )
    colours = ["red", "green", "blue", "yellow"]
    shapes = ["cube", "dice", "lego"]
    scene = [SceneBlock(i, colours[i % 4], shapes[(i // 4) % 3], (0.0, 0.0, 0.0)) for i in range(100)]
    reading = read_instruction(PAPER_EXAMPLES[0])
    z3_table = Table(
        title="Z3: λ1's constraints on a large staircase, 100-block scene (target < 100 ms at ~30)"
    )
    for col in ("size", "blocks", "median ms", "min ms", "max ms"):
        z3_table.add_column(col, justify="right")
    for size in (7, 8):
        slots = concept_slots(concepts, "staircase", (size,), 0.05)
        times = []
        for _ in range(repeats):
            t0 = time.perf_counter()
            solve(slots, reading.constraints, scene, f"a staircase of size {size}")
            times.append((time.perf_counter() - t0) * 1000)
        z3_table.add_row(
            str(size),
            str(len(slots)),
            f"{statistics.median(times):.1f}",
            f"{min(times):.1f}",
            f"{max(times):.1f}",
        )
    return table, z3_table


def main() -> None:
    """Run and print."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cold", type=int, default=5, help="cold runs per process")
    ap.add_argument("--repeats", type=int, default=5, help="warm repeats")
    ap.add_argument("--skip-paper", action="store_true", help="leave out the paper examples and Z3 at scale")
    args = ap.parse_args()
    con = Console()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        con.print(cold_table(args.cold, folder))
        con.print(warm_table(args.repeats, folder))
    con.print(reading_table())
    if not args.skip_paper:
        for t in paper_tables(args.repeats):
            con.print(t)


if __name__ == "__main__":
    main()
