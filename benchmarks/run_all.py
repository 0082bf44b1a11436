"""`make bench`: every benchmarks/bench_*.py in turn (plan search first), each with its wall time."""

from __future__ import annotations

import subprocess
import sys
import time
from pathlib import Path

HERE = Path(__file__).parent
FIRST = ["bench_plan.py", "bench_curriculum.py", "bench_eval.py", "bench_neural.py"]
BENCHES = FIRST + sorted(p.name for p in HERE.glob("bench_*.py") if p.name not in FIRST)


def main() -> None:
    """Run each benchmark script with this interpreter and print its wall time."""
    times = {}
    for name in BENCHES:
        if not (HERE / name).exists():
            continue
        print(f"\n===== {name} =====", flush=True)
        t = time.perf_counter()
        subprocess.run([sys.executable, str(HERE / name)], check=True)
        times[name] = time.perf_counter() - t
    print("\n===== wall times =====")
    for name, s in times.items():
        print(f"{name:24s} {s:8.1f} s")


if __name__ == "__main__":
    main()
