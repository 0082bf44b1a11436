"""The commands `spg --help` lists, in order, with the first paragraph of their help.

`spg --help` prints this index (spg.cli.lazy_commands) instead of importing every command's
dependencies; tests/cli/test_command_index.py checks it equals the registered commands. After
adding or renaming a command: `python -m spg.cli.command_index` rewrites the list.
"""

from __future__ import annotations

COMMANDS: tuple[tuple[str, str], ...] = (
    (
        "demo",
        "Generate data, learn the curriculum (I and II), evaluate (I, II, III), write runs/<time>/report.html.",
    ),
    (
        "do",
        "Follow an instruction with constraints: read it, ground it in the scene with Z3, build it with\n"
        "physics, re-check every constraint on the final scene.",
    ),
    (
        "eval",
        "Execute the test tasks with the learned library and score them against the paper's programs.",
    ),
    (
        "execute",
        "Execute a call on a random scene with physics; write the initial/final scenes and the actions.",
    ),
    (
        "learn",
        "Learn the concept named by the demonstrations' instructions and store it in the library.",
    ),
    (
        "curriculum",
        "Learn the 15 concepts in curriculum order, from primitives only, each reusing the ones before.",
    ),
    (
        "learn-color",
        "Learn the embedding of a colour word with everything else frozen; store it in grounding.pt.",
    ),
    (
        "perceive",
        "Detect the blocks of a keyframe from its RGB-D images and the camera; ground colour and shape.",
    ),
    (
        "plan",
        "Search the plans that best explain a demonstration with the library's concepts.",
    ),
    (
        "pretrain",
        "Pre-train move_head, pi_neural, the on-table classifier and the VAE; print held-out accuracies.",
    ),
    (
        "sketch",
        "Print the task sketch (concept, sizes, colour, shape) and its call.",
    ),
    (
        "studio",
        "Serve the studio on 127.0.0.1: place blocks in 3-D, save demonstrations, learn, run and replay.",
    ),
    (
        "library",
        "Inspect and extend a concept library.",
    ),
    (
        "demos",
        "Generate, record and collect demonstrations.",
    ),
    (
        "baseline",
        "Baselines measured beside SPG (spg eval --baseline).",
    ),
    (
        "llm",
        "A local language model for --llm-url (the llm-local extra of spg).",
    ),
)


def regenerate() -> str:
    """This file's text from the commands really registered (`python -m spg.cli.command_index`)."""
    import typer

    from spg.cli import commands  # noqa: F401  (registers every command)
    from spg.cli.app import app

    group = typer.main.get_command(app)
    assert isinstance(group, typer.core.TyperGroup)
    rows = []
    for name, cmd in group.commands.items():
        first = (cmd.help or "").strip().split("\n\n")[0]
        pieces = [line + "\n" for line in first.split("\n")]
        pieces[-1] = pieces[-1][:-1]
        text = "\n        ".join(repr(p) for p in pieces)
        rows.append(f"    (\n        {name!r},\n        {text},\n    ),")
    head = open(__file__).read().split("COMMANDS: tuple")[0]
    tail = "\n\n\ndef regenerate()" + open(__file__).read().split("\n\n\ndef regenerate()")[1]
    return head + "COMMANDS: tuple[tuple[str, str], ...] = (\n" + "\n".join(rows) + "\n)" + tail


if __name__ == "__main__":
    from spg.core.files import write_text_atomic

    write_text_atomic(__file__, regenerate())
