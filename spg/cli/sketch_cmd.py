"""`spg sketch`: read an instruction as a task sketch (offline parser, or an LLM backend)."""

from __future__ import annotations

import json

import typer

from spg.cli.app import app
from spg.cli.console import stdout_console


@app.command("sketch")
def sketch(
    instruction: str = typer.Argument(..., help="A build instruction, e.g. 'build a tower of 3 red cubes'."),
    llm_url: str | None = typer.Option(
        None, "--llm-url", help="Ask an OpenAI-compatible LLM (key: $SPG_LLM_API_KEY) instead of the parser."
    ),
    llm_model: str | None = typer.Option(None, "--llm-model", help="Model name for --llm-url."),
    as_json: bool = typer.Option(False, "--json"),
) -> None:
    """Print the task sketch (concept, sizes, colour, shape) and its call."""
    from spg.llm.client import ChatClient, LLMConfig
    from spg.llm.sketch import llm_sketch
    from spg.sketch import parse_instruction

    if llm_url:
        s = llm_sketch(ChatClient(LLMConfig(llm_url, llm_model or "")), instruction)
    else:
        s = parse_instruction(instruction)
    if as_json:
        fields = {"concept": s.concept, "sizes": list(s.sizes), "color": s.color, "shape": s.shape}
        print(json.dumps({**fields, "call": s.call_text(), "backend": "llm" if llm_url else "parser"}))
        return
    stdout_console().print(s.call_text(), highlight=False)
