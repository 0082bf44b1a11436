"""`spg llm serve`: a local language model behind an OpenAI-compatible server (extra `spg[llm-local]`)."""

from __future__ import annotations

import contextlib
from typing import Iterator

import typer

from spg.cli.console import stderr_console, stdout_console

app = typer.Typer(
    no_args_is_help=True, help="A local language model for --llm-url (the llm-local extra of spg)."
)


@app.command("serve")
def serve_command(
    model: str = typer.Option("gemma3-270m", "--model", help="The local model (its id is the --llm-model)."),
    port: int = typer.Option(8777, "--port", help="Port on 127.0.0.1 (0: any free port)."),
    threads: int | None = typer.Option(None, "--threads", help="CPU threads (default: every core)."),
    ctx: int = typer.Option(
        32768, "--ctx", help="Context length in tokens (prompt + answer; 32768 fits every SPG prompt)."
    ),
) -> None:
    """Serve the model on 127.0.0.1 until Ctrl-C; prints the --llm-url and --llm-model to use."""
    from spg.llm.local_model import LocalModelError, local_model
    from spg.llm.serve import ServeConfig, ServeError, serve

    out, err = stdout_console(), stderr_console()
    if not 0 <= port <= 65535:
        raise typer.BadParameter(f"expected 0..65535, got {port}", param_hint="--port")
    if ctx < 512:
        raise typer.BadParameter(f"expected at least 512 tokens, got {ctx}", param_hint="--ctx")

    @contextlib.contextmanager
    def loading(text: str) -> Iterator[None]:
        with err.status(text):
            yield

    def say(text: str) -> None:
        out.print(text, markup=False, highlight=False)
        out.file.flush()

    try:
        serve(ServeConfig(local_model(model), port, ctx, threads), say, loading)
    except (LocalModelError, ServeError) as exc:
        # markup off: the install hint's brackets (spg[llm-local]) must print as they are
        err.print(f"error: {exc}", markup=False, highlight=False)
        raise typer.Exit(exc.exit_code) from None
