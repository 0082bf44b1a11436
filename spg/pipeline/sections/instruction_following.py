"""The "Instruction following" section of the `spg demo` report: the paper's three examples (Q4)."""

from __future__ import annotations

from pathlib import Path
from typing import Callable

from spg.pipeline.report import ExtraSection

PAPER_EXAMPLES: tuple[str, ...] = (
    "Construct a staircase of size 5 such that all blocks have the same color as the block to their left. "
    "No block should have the same color as the block on top of it.",
    "Construct a tower of green die having the same height as the existing tower of white die.",
    "Construct a tower of total 6 blocks using alternating blue and red blocks.",
)


def instruction_following_section(run_dir: Path, log: Callable[[str], None]) -> ExtraSection | None:
    """Run the paper's λ1-λ3 with `spg do`'s agent in PyBullet; pictures, readings and checks.

    run_dir: the main job's folder (its learned library_I.json is used when present, else the
    paper's programs); log: progress messages.
    """
    from spg.agent.agent import do_instruction
    from spg.concepts import paper_concepts
    from spg.library import load_library

    lib_path = Path(run_dir) / "library_I.json"
    concepts = load_library(lib_path).concepts() if lib_path.exists() else paper_concepts()
    source = "the learned library of Dataset I" if lib_path.exists() else "the paper's programs"
    out_dir = Path(run_dir) / "instructions"
    lines = [
        f"The paper's three instructions (§5, Q4), followed by the agent of `spg do` with {source}: read by "
        "the constraint grammar, sizes read off the scene (find_size) or from totals, slots assigned by Z3, "
        "executed in PyBullet, and every constraint re-checked on the final physical scene.",
        "",
    ]
    images: list[tuple[str, Path]] = []
    data = []
    for i, text in enumerate(PAPER_EXAMPLES, start=1):
        log(f"instruction following: λ{i}")
        png = out_dir / f"lambda{i}.png"
        out = do_instruction(text, concepts, seed=i, png=png)
        lines += [f"λ{i}: {text}", f"   understood: {out.reading.understood(out.grounding.sizes)}"]
        lines.append(f"   call: {out.grounding.call}")
        for c in out.checks:
            lines.append(f"   {'✓' if c.satisfied else '✗'} {c.constraint}")
        t = out.timings
        lines.append(
            f"   parse {t['parse'] * 1000:.0f} ms, Z3 {t['solve'] * 1000:.0f} ms, execute {t['execute']:.2f} s"
            + (f"; ERROR: {out.error}" if out.error else "")
        )
        lines.append("")
        images.append((f"λ{i}: {out.grounding.call}", png))
        data.append(
            {
                "instruction": text,
                "understood": out.reading.understood(out.grounding.sizes),
                "call": out.grounding.call,
                "checks": [{"constraint": c.constraint, "satisfied": c.satisfied} for c in out.checks],
                "timings_s": dict(t),
                "error": out.error,
            }
        )
    from spg.agent.corpus.evaluate import summary_lines

    corpus_lines, corpus_data = summary_lines()
    lines += corpus_lines
    data.append({"corpus": corpus_data})
    return ExtraSection("Instruction following", "\n".join(lines), tuple(images), data, preformatted=True)
