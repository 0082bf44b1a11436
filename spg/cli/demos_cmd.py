"""`spg demos generate|datasets`: record physically simulated demonstrations."""

from __future__ import annotations

import time
from pathlib import Path

import typer
from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeElapsedColumn

from spg.cli.console import stderr_console, stdout_console
from spg.cli.options import (
    BACKEND_HELP,
    RAY_ADDRESS_HELP,
    WORKERS_HELP,
    UsageError,
    parallel_config,
    parse_sizes,
)
from spg.cli.record_cmd import record

app = typer.Typer(no_args_is_help=True, help="Generate, record and collect demonstrations.")
app.command("record")(record)


def _parse_size_arg(text: str) -> list[int] | list[tuple[int, ...]]:
    """'3,4,5' -> [3,4,5]; '3x2,4x3' -> [(3,2),(4,3)] for two-size concepts."""
    if "x" in text:
        out: list[tuple[int, ...]] = []
        for part in text.split(","):
            try:
                out.append(tuple(int(v) for v in part.strip().split("x")))
            except ValueError:
                raise UsageError(f"--sizes: cannot read {part!r} (expected e.g. 3x2,4x3)") from None
        return out
    return parse_sizes(text)


@app.command("generate")
def generate(
    concept: str = typer.Option(
        ..., "--concept", help="Concept to demonstrate (a paper concept or one in --program)."
    ),
    program: Path | None = typer.Option(None, "--program", help="SPG program file defining the concept."),
    rename: str | None = typer.Option(
        None, "--rename", help="Name used in the instructions instead (e.g. rewot)."
    ),
    sizes: str = typer.Option("3,4,5", "--sizes", help="e.g. 3,4,5 or 6-10; 3x2,4x3 for two sizes."),
    count: int = typer.Option(3, "--count", help="Demonstrations per size."),
    seed: int = typer.Option(0, "--seed"),
    out: Path = typer.Option(..., "--out", help="Output folder."),
    noise: str = typer.Option("", "--noise", help="e.g. jitter=0.1,drop,wrong"),
    distractors: int | None = typer.Option(
        None, "--distractors", help="Distractor blocks (default 3-8 at random)."
    ),
    images: bool = typer.Option(True, "--images/--no-images", help="Render RGB-D keyframes."),
) -> None:
    """Demonstrate a concept: execute its program with physics on random scenes, keyframe each placement."""
    from spg.demos.generate import write_demo_set
    from spg.demos.noise import NoiseConfig

    text = None
    if program is not None:
        if not program.exists():
            raise UsageError(f"{program}: no such program file")
        text = program.read_text()
    size_list = _parse_size_arg(sizes)
    t0 = time.perf_counter()
    cols = (TextColumn("demonstrations"), BarColumn(), MofNCompleteColumn(), TimeElapsedColumn())
    err = stderr_console()
    with Progress(*cols, console=err, transient=True, disable=not err.is_terminal) as bar:
        job = bar.add_task("", total=len(size_list) * count)
        paths = write_demo_set(
            concept,
            text,
            rename,
            size_list,
            count,
            seed,
            out,
            n_distractors=distractors,
            render=images,
            noise=NoiseConfig.parse(noise),
            program_source=str(program or "<paper>"),
            on_demo=lambda p: bar.advance(job),
        )
    noun = "demonstration" if len(paths) == 1 else "demonstrations"
    stdout_console().print(
        f"wrote {len(paths)} {noun} of {rename or concept} to {out} in {time.perf_counter() - t0:.1f} s"
    )


@app.command("datasets")
def datasets(
    out: Path = typer.Option(Path("data"), "--out"),
    seed: int = typer.Option(0, "--seed"),
    which: str = typer.Option("I,II,III", "--which", help="Any of I, II, III."),
    images: bool = typer.Option(True, "--images/--no-images"),
    noise: str = typer.Option("", "--noise"),
    workers: int | None = typer.Option(None, "--workers", help=WORKERS_HELP),
    backend: str = typer.Option("processes", "--backend", help=BACKEND_HELP),
    ray_address: str | None = typer.Option(None, "--ray-address", help=RAY_ADDRESS_HELP),
) -> None:
    """Write the learning demonstrations of Datasets I, II and III for all 15 concepts."""
    from spg.demos.datasets import write_datasets
    from spg.demos.noise import NoiseConfig

    t0 = time.perf_counter()
    result = write_datasets(
        out,
        seed,
        [w.strip() for w in which.split(",") if w.strip()],
        render=images,
        noise=NoiseConfig.parse(noise),
        parallel=parallel_config(workers, backend, ray_address),
    )
    n = sum(len(v) for v in result.values())
    stdout_console().print(
        f"wrote {n} demonstrations ({', '.join(f'{k}: {len(v)}' for k, v in result.items())}) "
        f"to {out} in {time.perf_counter() - t0:.1f} s"
    )
