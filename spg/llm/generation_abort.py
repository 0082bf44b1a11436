"""Stop a generation nobody waits for any more: the client went away, or the server is stopping.

llama-cpp-python's server runs a completion in a worker thread and has no way to stop it: a
client that times out (our ChatClient after `LLMConfig.timeout`) leaves the model generating,
and every later request waits behind it; on Ctrl-C uvicorn waits for that thread, so `spg llm
serve` did not exit until the generation ended (minutes, on a long prompt). llama.cpp offers the
hook: an abort callback that `llama_decode` asks between the steps of its compute graph
(``llama_set_abort_callback``); when it answers true the decode returns an error and the
completion ends with an exception (HTTP 500 to a client that is gone anyway).

* `Aborter.install(llama)` sets that callback on a loaded ``llama_cpp.Llama`` and wraps its
  ``create_completion`` (every chat and text completion goes through it) so the aborter knows
  which request's generation is running;
* `DisconnectWatch(app)` is ASGI middleware: it reads a request's body, then waits on the
  connection; when the client disconnects it sets that request's flag, and the callback aborts its
  generation (only its own: a request still waiting for the model is not touched);
* `Aborter.stop()` (`spg llm serve` calls it on SIGINT/SIGTERM) aborts the running generation and
  every later one, so the server shuts down at once.
"""

from __future__ import annotations

import asyncio
import contextvars
import ctypes
import threading
from typing import Any, Awaitable, Callable

Scope = dict[str, Any]
Message = dict[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]

# the flag of the request being served; anyio's worker threads inherit it (contextvars are copied)
_GONE: contextvars.ContextVar[threading.Event | None] = contextvars.ContextVar("spg_llm_gone", default=None)


class Aborter:
    """The abort callback of one loaded model: true when the running request's client is gone or
    the server is stopping."""

    def __init__(self) -> None:
        self.stopping = threading.Event()
        self._current: threading.Event | None = None
        self.aborted = 0  # generations stopped (for tests and logs)
        self._callback: Any = None  # the ctypes callback, kept alive as long as the model uses it

    def should_abort(self) -> bool:
        """What llama.cpp's callback answers."""
        current = self._current
        if self.stopping.is_set() or (current is not None and current.is_set()):
            return True
        return False

    def stop(self) -> None:
        """Abort the running generation and every later one (the server is stopping)."""
        self.stopping.set()

    def install(self, llama: Any) -> None:
        """Set the abort callback on `llama` (a llama_cpp.Llama) and track which request it serves."""
        from llama_cpp import llama_cpp as C

        def callback(_data: Any) -> bool:
            return self.should_abort()

        self._callback = C.ggml_abort_callback(callback)
        C.llama_set_abort_callback(llama._ctx.ctx, self._callback, ctypes.c_void_p())
        original = llama.create_completion

        def create_completion(*args: Any, **kwargs: Any) -> Any:
            self._current = _GONE.get()
            try:
                result = original(*args, **kwargs)
            except RuntimeError:
                if self.should_abort():
                    self.aborted += 1
                raise
            finally:
                self._current = None
            return result

        llama.create_completion = create_completion


class DisconnectWatch:
    """ASGI middleware: a request whose client disconnects has its flag set (see the module doc)."""

    def __init__(self, app: Callable[[Scope, Receive, Send], Awaitable[None]]):
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        body: list[Message] = []
        while True:  # the whole request first: after it, receive() returns only on disconnect
            message = await receive()
            body.append(message)
            if message["type"] != "http.request" or not message.get("more_body"):
                break
        gone = threading.Event()
        disconnected = asyncio.Event()
        ended = body[-1]["type"] == "http.disconnect"  # gone before the body was complete

        async def watch() -> None:
            if ended or (await receive())["type"] == "http.disconnect":
                gone.set()
                disconnected.set()

        async def replay() -> Message:
            if body:
                return body.pop(0)
            await disconnected.wait()
            return {"type": "http.disconnect"}

        token = _GONE.set(gone)
        watcher = asyncio.ensure_future(watch())
        try:
            await self.app(scope, replay, send)
        finally:
            watcher.cancel()
            _GONE.reset(token)
