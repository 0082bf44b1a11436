"""Mutation testing of the decision modules with mutmut 3, one module at a time.

    python tools/mutate.py                 # every module of tools/mutation.toml, all its mutants
    python tools/mutate.py --sample        # CI's fixed sample (each module's sample functions)
    python tools/mutate.py --module spg/llm/reading.py

Each module gets a scratch tree (a copy of spg/, tests/ and the files the tests read) under
--out, with a setup.cfg that makes mutmut mutate that module only and run only the module's tests
(mutmut narrows them further to the tests that call the mutated function), so a module's mutants
never wait on the whole suite. The worktree itself is never rewritten. Prints the kill rate per
module; killed counts the mutants a test failed on or that ran out of time; survivors are listed
in --out/<module>/survivors.txt (with --diffs, each with its `mutmut show` diff; or run
`python -m mutmut show NAME` in --out/<module>).

mutmut rather than cosmic-ray: mutmut 3 imports the tests once and forks a worker per mutant, so
a mutant costs its covering tests, not a fresh interpreter importing torch and PyBullet (several
seconds each under cosmic-ray); its per-function test selection is what makes 2 cores enough.
"""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
import tomllib
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
CONFIG = ROOT / "tools" / "mutation.toml"
KILLED = {"killed", "timeout", "caught by type check", "segfault"}
STATUS = {
    1: "killed",
    3: "killed",
    0: "survived",
    5: "no tests",
    33: "no tests",
    34: "skipped",
    36: "timeout",
    37: "caught by type check",
    -24: "timeout",
    24: "timeout",
    152: "timeout",
    255: "timeout",
    -11: "segfault",
    -9: "segfault",
}


@dataclass(frozen=True)
class Module:
    path: str
    tests: tuple[str, ...]
    sample_functions: tuple[str, ...]
    sample_tests: tuple[str, ...]

    @property
    def dotted(self) -> str:
        return self.path.removesuffix(".py").replace("/", ".")

    @property
    def slug(self) -> str:
        return self.dotted.replace(".", "_")


@dataclass(frozen=True)
class Tally:
    module: str
    by_status: dict[str, int]
    survivors: tuple[str, ...]

    @property
    def total(self) -> int:
        return sum(n for s, n in self.by_status.items() if s != "skipped")

    @property
    def killed(self) -> int:
        return sum(n for s, n in self.by_status.items() if s in KILLED)

    @property
    def rate(self) -> float:
        return self.killed / self.total if self.total else 0.0


def load_config(path: Path) -> tuple[dict[str, object], list[Module]]:
    data = tomllib.loads(path.read_text())
    modules = [
        Module(
            path=m["path"],
            tests=tuple(m["tests"]),
            sample_functions=tuple(m.get("sample_functions", ())),
            sample_tests=tuple(m.get("sample_tests", ())),
        )
        for m in data["module"]
    ]
    for m in modules:
        if not (ROOT / m.path).is_file():
            raise SystemExit(f"{path}: module {m.path}: no such file (renamed? fix its path here)")
    return data.get("settings", {}), modules


def mutant_patterns(module: Module) -> list[str]:
    """mutmut's names of the mutants of the sample functions: `f` or `Class.method`."""
    patterns = []
    for name in module.sample_functions:
        if "." in name:
            cls, method = name.split(".", 1)
            patterns.append(f"{module.dotted}.x\u01c1{cls}\u01c1{method}__mutmut_*")
        else:
            patterns.append(f"{module.dotted}.x_{name}__mutmut_*")
    return patterns


def scratch_tree(module: Module, work: Path, also_copy: list[str]) -> None:
    """A copy of the worktree's sources and tests with a setup.cfg for this module alone."""
    shutil.rmtree(work, ignore_errors=True)
    work.mkdir(parents=True)
    ignore = shutil.ignore_patterns("__pycache__", "*.pyc", ".pytest_cache")
    for name in ["spg", "tests", *also_copy]:
        src = ROOT / name
        if src.is_dir():
            shutil.copytree(src, work / name, ignore=ignore)
        elif src.is_file():
            shutil.copy2(src, work / name)


def write_setup_cfg(module: Module, work: Path, tests: tuple[str, ...]) -> None:
    def lines(values: tuple[str, ...] | list[str]) -> str:
        return "".join(f"\n    {v}" for v in values)

    also = [p.name for p in work.iterdir() if p.name not in ("spg", "tests", "setup.cfg", "mutants")]
    (work / "setup.cfg").write_text(
        "[mutmut]\n"
        "source_paths = spg\n"
        f"only_mutate ={lines([module.path])}\n"
        f"pytest_add_cli_args_test_selection ={lines(tests)}\n"
        f"pytest_add_cli_args ={lines(['-p', 'no:xdist', '-p', 'no:cacheprovider', '-q'])}\n"
        f"also_copy ={lines(also)}\n"
        "use_git_change_detection = false\n"
        "process_isolation = forkserver\n"
    )


def tally(module: Module, work: Path) -> Tally:
    meta = work / "mutants" / (module.path + ".meta")
    codes: dict[str, int | None] = json.loads(meta.read_text())["exit_code_by_key"] if meta.exists() else {}
    by_status: dict[str, int] = {}
    survivors = []
    for name, code in sorted(codes.items()):
        if code is None:  # not run: outside the sample (or the run was interrupted)
            continue
        status = STATUS.get(code, "suspicious")
        by_status[status] = by_status.get(status, 0) + 1
        if status not in KILLED and status != "skipped":
            survivors.append(name)
    return Tally(module.path, by_status, tuple(survivors))


def run_module(
    module: Module, out: Path, also_copy: list[str], sample: bool, children: int, diffs: bool
) -> Tally:
    work = out / module.slug
    scratch_tree(module, work, also_copy)
    tests = module.sample_tests if sample else module.tests
    write_setup_cfg(module, work, tests)
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "PYTEST_ADDOPTS")}
    env["SPG_TESTS_ONCE_DIR"] = str(work / "once")
    env.setdefault("OMP_NUM_THREADS", "1")
    cmd = [sys.executable, "-m", "mutmut", "run", "--max-children", str(children)]
    if sample:
        cmd += mutant_patterns(module)
    with open(work / "mutmut.log", "w") as log:
        subprocess.run(cmd, cwd=work, env=env, stdout=log, stderr=subprocess.STDOUT, check=False)
    result = tally(module, work)
    with open(work / "survivors.txt", "w") as f:
        for name in result.survivors if diffs else ():
            shown = subprocess.run(
                [sys.executable, "-m", "mutmut", "show", name],
                cwd=work,
                env=env,
                capture_output=True,
                text=True,
                check=False,
            )
            f.write(f"## {name}\n{shown.stdout}\n")
        if not diffs:
            f.write("".join(f"{name}\n" for name in result.survivors))
    return result


def report(tallies: list[Tally]) -> str:
    rows = ["module                              mutants  killed  survived  no-tests  kill rate"]
    for t in tallies:
        rows.append(
            f"{t.module:<36}{t.total:>7}{t.killed:>8}{t.by_status.get('survived', 0):>10}"
            f"{t.by_status.get('no tests', 0):>10}{t.rate:>10.1%}"
        )
    total = sum(t.total for t in tallies)
    killed = sum(t.killed for t in tallies)
    rows.append(f"{'all':<36}{total:>7}{killed:>8}{'':>20}{killed / total if total else 0:>10.1%}")
    return "\n".join(rows)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sample", action="store_true", help="CI's fixed sample only")
    parser.add_argument("--module", action="append", default=[], help="only this module (repeatable)")
    parser.add_argument("--out", type=Path, default=ROOT / "runs" / "mutate")
    parser.add_argument("--max-children", type=int, default=os.cpu_count() or 2)
    parser.add_argument("--config", type=Path, default=CONFIG)
    parser.add_argument("--diffs", action="store_true", help="write each survivor's diff (`mutmut show`)")
    args = parser.parse_args()
    settings, modules = load_config(args.config)
    if args.module:
        unknown = set(args.module) - {m.path for m in modules}
        if unknown:
            raise SystemExit(f"{args.config}: no module {sorted(unknown)}")
        by_path = {m.path: m for m in modules}
        modules = [by_path[p] for p in dict.fromkeys(args.module)]  # in the order given
    if args.sample:
        modules = [m for m in modules if m.sample_functions]
    also_copy = [str(p) for p in settings.get("also_copy", [])]  # type: ignore[attr-defined]
    tallies = []
    for module in modules:
        result = run_module(module, args.out, also_copy, args.sample, args.max_children, args.diffs)
        print(f"{module.path}: {result.killed}/{result.total} killed ({result.rate:.1%})", flush=True)
        tallies.append(result)
    table = report(tallies)
    print(table)
    (args.out / ("sample.txt" if args.sample else "kill_rates.txt")).write_text(table + "\n")
    if args.sample:
        floor = float(settings.get("sample_min_kill_rate", 0.9))  # type: ignore[arg-type]
        low = [t for t in tallies if t.rate < floor or t.total == 0]
        for t in low:
            print(
                f"{t.module}: sample kill rate {t.rate:.1%} < {floor:.0%}; survivors: {', '.join(t.survivors)}"
            )
        return 1 if low else 0
    return 0


if __name__ == "__main__":
    sys.exit(main())
