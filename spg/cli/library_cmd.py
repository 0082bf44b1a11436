"""`spg library show|add`: print learned programs, add hand-written concepts."""

from __future__ import annotations

from pathlib import Path

import typer
from rich.syntax import Syntax

from spg.cli.console import stdout_console, styled
from spg.library import Provenance, add_program, load_library, save_library
from spg.library.store import now_iso

app = typer.Typer(no_args_is_help=True, help="Inspect and extend a concept library.")


@app.command("show")
def show(
    library: Path = typer.Argument(..., help="Library file (JSON)."),
    name: str | None = typer.Argument(None, help="One concept to print."),
) -> None:
    """Print the library's programs with their provenance."""
    lib = load_library(library)
    out = stdout_console()
    entries = [lib.get(name)] if name else list(lib.entries)
    if not entries:
        out.print(f"{library}: the library is empty (primitives only)")
    for e in entries:
        p = e.provenance
        score = f", score {p.score:.3f}" if p.score is not None else ""
        demos = f", from {len(p.demos)} demonstration(s)" if p.demos else ""
        out.print(
            styled(
                (e.name, "bold"), f"({', '.join(e.concept.params)})  ", (f"{p.origin}{score}{demos}", "dim")
            )
        )
        if p.proposer or p.sketcher:
            model = f" (model {p.llm_model})" if p.llm_model else ""
            out.print(
                styled("  ", (f"sketch: {p.sketcher or '?'}; proposer: {p.proposer or '?'}{model}", "dim"))
            )
        if p.demo_scores:
            per = ", ".join(f"{s:.3f}" for s in p.demo_scores)
            out.print(styled("  ", (f"per demonstration: {per}", "dim")))
        for o in p.outliers:
            out.print(styled("  ", (f"allowed to disagree: {o}", "yellow")))
        if p.unseen:
            out.print(styled("  ", ("at sizes no demonstration showed: " + "; ".join(p.unseen), "dim")))
        out.print(Syntax(e.concept.source, "python", theme="ansi_light", background_color="default"))


@app.command("add")
def add(
    library: Path = typer.Argument(..., help="Library file (created if missing)."),
    program: Path = typer.Option(..., "--program", help="SPG program file with one or more concepts."),
) -> None:
    """Validate a hand-written program file and add its concepts to the library (atomically)."""
    if not program.exists():
        raise FileNotFoundError(f"{program}: no such program file")
    lib = load_library(library, missing_ok=True)
    before = set(lib.names)
    lib = add_program(
        lib, program.read_text(), str(program), Provenance(origin="hand-written", created=now_iso())
    )
    save_library(lib, library)
    added = [n for n in lib.names if n not in before]
    replaced = [n for n in lib.names if n in before and n in _names_in(program)]
    msg = f"{library}: added {', '.join(added) or 'nothing new'}"
    if replaced:
        msg += f"; replaced {', '.join(replaced)}"
    stdout_console().print(msg)


def _names_in(program: Path) -> set[str]:
    from spg.lang import parse_program

    try:
        return {c.name for c in parse_program(program.read_text(), known_concepts=())}
    except Exception:
        return set()
