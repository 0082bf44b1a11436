"""The REAL local server stops generations nobody waits for (spg.llm.generation_abort).

One server (Gemma 3 270M, one thread) and a generation made long on purpose: up to 8000 tokens
with the end-of-turn and end-of-text tokens forbidden (logit_bias), tens of seconds at the least.
Before the fix a client that timed out left the server generating, so the next request waited
behind it, and Ctrl-C (SIGINT) waited for the generation too: `stop()` had to kill the server.

The other tests need no model: the middleware and the callback on fakes.
"""

from __future__ import annotations

import asyncio
import json
import threading
import time
import urllib.error
import urllib.request
from typing import Any, Iterator

import pytest

from spg.llm.client import ChatClient, Decoding, LLMConfig, LLMError
from spg.llm.generation_abort import Aborter, DisconnectWatch

from .test_local_model import need_extra

EOS, END_OF_TURN = 1, 106  # Gemma's <eos> and <end_of_turn>


def _long_request(url: str, timeout: float) -> None:
    """A chat completion that would run for thousands of tokens; raises on time-out or HTTP error."""
    body = {
        "model": "gemma3-270m",
        "messages": [{"role": "user", "content": "Count from one to ten thousand: one, two, three,"}],
        "temperature": 0.0,
        "max_tokens": 8000,
        "logit_bias": {str(EOS): -100.0, str(END_OF_TURN): -100.0},
    }
    req = urllib.request.Request(
        url + "/chat/completions",
        data=json.dumps(body).encode(),
        headers={"Content-Type": "application/json"},
        method="POST",
    )
    with urllib.request.urlopen(req, timeout=timeout) as resp:  # noqa: S310 - 127.0.0.1
        resp.read()


@pytest.fixture(scope="module")
def server() -> Iterator[Any]:
    """One real server for the two tests below (the second one stops it)."""
    need_extra()
    from spg.llm.local_server import LocalServer

    with LocalServer(startup_timeout=180, threads=1) as srv:
        yield srv


def test_real_server_drops_a_generation_whose_client_timed_out(server):
    with pytest.raises(TimeoutError):  # the client gives up after 3 s
        _long_request(server.url, timeout=3)
    short = ChatClient(LLMConfig(server.url, server.model, timeout=40, constrain="off"))
    answer = short.complete([{"role": "user", "content": "Say yes."}], Decoding(max_tokens=4))
    assert isinstance(answer, str)  # before the fix: LLMError, no answer within 40 s (still generating)


def test_real_server_exits_at_once_on_ctrl_c_during_a_generation(server):
    outcome: list[BaseException] = []

    def run() -> None:
        try:
            _long_request(server.url, timeout=120)
        except (urllib.error.URLError, OSError, LLMError) as err:
            outcome.append(err)

    worker = threading.Thread(target=run, daemon=True)
    worker.start()
    time.sleep(3)
    assert worker.is_alive()  # the generation is under way
    t = time.monotonic()
    code = server.stop()  # SIGINT; killed after 10 s (exit status -9) if it does not stop
    stopped_in = time.monotonic() - t
    worker.join(timeout=10)
    assert code == 0 and stopped_in < 10  # before the fix: -9 (it waited for the generation)
    assert outcome and not worker.is_alive()  # the request ended with an error, not an answer


class _Llama:
    """What Aborter.install touches: a context and create_completion."""

    class _Ctx:
        ctx = None

    def __init__(self, body: Any):
        self._ctx = self._Ctx()
        self.body = body

    def create_completion(self, **kwargs: Any) -> Any:
        return self.body()


def _install(monkeypatch: pytest.MonkeyPatch, llama: _Llama) -> Aborter:
    pytest.importorskip("llama_cpp")
    from llama_cpp import llama_cpp as C

    set_calls: list[Any] = []
    monkeypatch.setattr(C, "llama_set_abort_callback", lambda ctx, cb, data: set_calls.append(cb))
    aborter = Aborter()
    aborter.install(llama)
    assert len(set_calls) == 1
    return aborter


def test_the_callback_aborts_only_the_request_whose_client_left(monkeypatch):
    gone = threading.Event()
    seen: list[bool] = []

    def body() -> str:
        seen.append(aborter.should_abort())
        gone.set()
        seen.append(aborter.should_abort())
        return "done"

    llama = _Llama(body)
    aborter = _install(monkeypatch, llama)
    from spg.llm import generation_abort

    token = generation_abort._GONE.set(gone)
    try:
        assert llama.create_completion() == "done"
    finally:
        generation_abort._GONE.reset(token)
    assert seen == [False, True]
    assert not aborter.should_abort()  # no request running: another request's flag does not count
    aborter.stop()
    assert aborter.should_abort()  # stopping: every generation, running or later


def test_a_decode_error_after_abort_is_counted(monkeypatch):
    def body() -> str:
        aborter.stop()
        raise RuntimeError("llama_decode returned 2")

    llama = _Llama(body)
    aborter = _install(monkeypatch, llama)
    with pytest.raises(RuntimeError):
        llama.create_completion()
    assert aborter.aborted == 1


def _run_watch(messages: list[dict[str, Any]], disconnect_after: float | None) -> tuple[bool, bytes]:
    """DisconnectWatch around an app that reads the body and then waits 0.3 s (a generation):
    whether the request's flag was set at the end, and the body the app read."""
    from spg.llm import generation_abort

    flags: list[bool] = []
    got: list[bytes] = []

    async def app(scope: Any, receive: Any, send: Any) -> None:
        msg = await receive()
        got.append(msg.get("body", b""))
        flag = generation_abort._GONE.get()
        assert flag is not None
        await asyncio.sleep(0.3)
        flags.append(flag.is_set())

    async def main() -> None:
        queue = list(messages)
        closed = asyncio.Event()

        async def receive() -> dict[str, Any]:
            if queue:
                return queue.pop(0)
            await closed.wait()
            return {"type": "http.disconnect"}

        async def send(message: Any) -> None:
            return None

        async def close_later() -> None:
            if disconnect_after is not None:
                await asyncio.sleep(disconnect_after)
                closed.set()

        closer = asyncio.ensure_future(close_later())
        await DisconnectWatch(app)({"type": "http"}, receive, send)
        closer.cancel()

    asyncio.run(main())
    return flags[0], got[0]


def test_disconnect_watch_flags_a_client_that_leaves_mid_generation():
    body = [{"type": "http.request", "body": b'{"a": 1}', "more_body": False}]
    assert _run_watch(body, disconnect_after=0.1) == (True, b'{"a": 1}')


def test_disconnect_watch_leaves_a_waiting_client_alone():
    body = [{"type": "http.request", "body": b"x", "more_body": False}]
    assert _run_watch(body, disconnect_after=None) == (False, b"x")
