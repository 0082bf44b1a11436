"""`spg llm serve`: llama.cpp's OpenAI-compatible server (llama-cpp-python) on 127.0.0.1, in this process.

The model file comes from its PyPI package (spg.llm.local_model); the server speaks the model's
own chat format (Gemma's turns, with the system text at the head of the first user turn as Gemma
3's template puts it; never the server's fallback `<<SYS>>` format) and samples grammar-constrained
requests on the best tokens first (spg.llm.grammar_sampling); `/v1/models` lists the id
to pass as `--llm-model`. The socket is bound before the model loads, so a port in use is one
clear error. A generation whose client disconnects (a client time-out) is aborted, and Ctrl-C
(SIGINT) or SIGTERM aborts the running one before uvicorn's graceful shutdown, so the server
stops at once (spg.llm.generation_abort).
"""

from __future__ import annotations

import os
import socket
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Callable

from spg.core.errors import SpgError
from spg.llm.generation_abort import Aborter, DisconnectWatch
from spg.llm.local_model import LocalModel, model_file, require

HOST = "127.0.0.1"
DEFAULT_PORT = 8777
# Gemma 3 270M's trained context: the longest prompt SPG sends (the scene-graph baseline's for
# arch_bridge, 15,589 tokens) fits; measured resident memory of the loaded model 482 MB at 8192
# tokens, 916 MB at 32768.
DEFAULT_CTX = 32768
READY = "ready:"  # the line that names the URL and model (spg.llm.local_server waits for it)
GEMMA_CHAT_FORMAT = "spg-gemma"


class ServeError(SpgError):
    """The server cannot start (port in use, model does not load)."""


@dataclass(frozen=True)
class ServeConfig:
    """What to serve and how: model, port (0: any free one), context length, CPU threads."""

    model: LocalModel
    port: int = DEFAULT_PORT
    n_ctx: int = DEFAULT_CTX
    threads: int | None = None  # None: every core


def _gemma_format(messages: list[Any], **kwargs: Any) -> Any:
    """Gemma's turns; the system text opens the first user turn (as Gemma 3's own template does)."""
    from llama_cpp.llama_chat_format import ChatFormatterResponse

    system = "\n\n".join(str(m["content"]) for m in messages if m["role"] == "system")
    prompt, first = "", True
    for m in messages:
        if m["role"] == "system":
            continue
        role = "model" if m["role"] == "assistant" else "user"
        text = str(m["content"] or "")
        if first and role == "user" and system:
            text, first = f"{system}\n\n{text}", False
        prompt += f"<start_of_turn>{role}\n{text}<end_of_turn>\n"
    return ChatFormatterResponse(prompt=prompt + "<start_of_turn>model\n", stop="<end_of_turn>")


def _register_chat_format() -> None:
    """Register `spg-gemma` with llama-cpp-python (once)."""
    from llama_cpp import llama_chat_format as fmt

    try:
        fmt.get_chat_completion_handler(GEMMA_CHAT_FORMAT)
    except fmt.LlamaChatCompletionHandlerNotFoundException:
        fmt.register_chat_format(GEMMA_CHAT_FORMAT)(_gemma_format)


def _chat_format(model: LocalModel) -> str:
    return GEMMA_CHAT_FORMAT if model.chat_format == "gemma" else model.chat_format


def bind(port: int) -> socket.socket:
    """A listening socket on 127.0.0.1:port, or ServeError naming the port."""
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
    try:
        sock.bind((HOST, port))
    except OSError as err:
        sock.close()
        raise ServeError(f"--port {port}: cannot listen on {HOST}:{port} ({err.strerror})") from None
    return sock


def make_app(path: Path, cfg: ServeConfig, aborter: Aborter | None = None) -> Any:
    """llama-cpp-python's FastAPI app serving `path` under the model's id (loads the model), behind
    DisconnectWatch; `aborter` (default: a new one) stops the generations nobody waits for."""
    require("llama_cpp")
    require("llama_cpp.server.app")
    from llama_cpp.server.app import create_app
    from llama_cpp.server.settings import ModelSettings, ServerSettings

    _register_chat_format()
    threads = cfg.threads or os.cpu_count() or 1
    model = ModelSettings(
        model=str(path),
        model_alias=cfg.model.id,
        chat_format=_chat_format(cfg.model),
        n_ctx=cfg.n_ctx,
        n_threads=threads,
        n_threads_batch=threads,
        # logits of the last token only (the server's default keeps every prompt token's: an n_ctx x
        # 262,144-vocabulary float array, 32 GiB at 32768 tokens, and the output layer run on every
        # prompt token); our requests ask for no logprobs
        logits_all=False,
        verbose=False,
    )
    # interrupt_requests off: a second client's request waits instead of cutting the first short
    server = ServerSettings(host=HOST, port=cfg.port, interrupt_requests=False)
    try:
        app = create_app(server_settings=server, model_settings=[model])
    except (ValueError, RuntimeError) as err:
        raise ServeError(f"{path}: the model does not load ({err})") from None
    llama = _loaded_model()
    if llama is None:
        raise ServeError(f"{path}: llama-cpp-python's server holds no loaded model (unknown version?)")
    from spg.llm.grammar_sampling import install

    install(llama)  # the served model judges grammar on its best tokens first
    (aborter or Aborter()).install(llama)
    return DisconnectWatch(app)


def _loaded_model() -> Any:
    """The llama_cpp.Llama that llama-cpp-python's server app loaded, or None."""
    from llama_cpp.server import app as server_app

    proxy = getattr(server_app, "_llama_proxy", None)
    return getattr(proxy, "_current_model", None)


def serve(cfg: ServeConfig, say: Callable[[str], None], loading: Callable[[str], Any]) -> None:
    """Assemble (once), load, and serve until Ctrl-C. `loading(text)` is a context showing progress."""
    require("llama_cpp")
    require("uvicorn")
    import uvicorn

    sock = bind(cfg.port)
    try:
        with loading(f"preparing {cfg.model.id}"):
            path = model_file(cfg.model, say=say)
        aborter = Aborter()
        with loading(f"loading {path.name}"):
            app = make_app(path, cfg, aborter)
        port = sock.getsockname()[1]
        url = f"http://{HOST}:{port}/v1"
        say(f"{READY} --llm-url {url} --llm-model {cfg.model.id}")
        say(f"serving {cfg.model.description} on {url} (OpenAI-compatible; Ctrl-C stops it)")
        config = uvicorn.Config(app, log_level="warning", timeout_graceful_shutdown=5)

        class Server(uvicorn.Server):
            def handle_exit(self, sig: int, frame: Any) -> None:
                aborter.stop()  # the running generation ends now, not after its last token
                super().handle_exit(sig, frame)

        try:
            Server(config).run(sockets=[sock])
        except KeyboardInterrupt:
            pass  # uvicorn re-raises the Ctrl-C it handled, after its graceful shutdown
    finally:
        sock.close()
    say("stopped")
