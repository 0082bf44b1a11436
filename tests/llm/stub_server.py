"""A STUB LLM server for tests: speaks the OpenAI chat-completions API on 127.0.0.1 only.

It is not a language model: it returns the answers a test queues, in order, and records every
request (path, headers, JSON body) so tests can check what the client sent.
"""

from __future__ import annotations

import json
import threading
import time
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer


class StubLLM:
    """Queued answers out, recorded requests in; `status`/`raw`/`delay` simulate failures."""

    def __init__(self) -> None:
        self.answers: list[str] = []
        self.requests: list[dict] = []
        self.status = 200
        self.raw: bytes | None = None
        self.delay = 0.0
        self.refuse_fields: set[str] = set()  # answer HTTP 400 to a request carrying one of these
        stub = self

        class Handler(BaseHTTPRequestHandler):
            def do_POST(self) -> None:  # noqa: N802 - http.server API
                length = int(self.headers.get("Content-Length", 0))
                body = json.loads(self.rfile.read(length) or b"{}")
                stub.requests.append({"path": self.path, "headers": dict(self.headers), "body": body})
                if stub.delay:
                    time.sleep(stub.delay)
                status = 400 if stub.refuse_fields & set(body) else stub.status
                if status != 200:
                    payload = b'{"error": "stub failure"}'
                elif stub.raw is not None:
                    payload = stub.raw
                else:
                    text = stub.answers.pop(0) if stub.answers else ""
                    payload = json.dumps(
                        {
                            "id": "stub",
                            "object": "chat.completion",
                            "model": body.get("model"),
                            "choices": [
                                {
                                    "index": 0,
                                    "message": {"role": "assistant", "content": text},
                                    "finish_reason": "stop",
                                }
                            ],
                        }
                    ).encode()
                self.send_response(status)
                self.send_header("Content-Type", "application/json")
                self.send_header("Content-Length", str(len(payload)))
                self.end_headers()
                try:
                    self.wfile.write(payload)
                except (BrokenPipeError, ConnectionResetError):
                    pass

            def log_message(self, *args: object) -> None:
                pass

        self.server = ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.server.daemon_threads = True
        # shutdown() waits for serve_forever's next poll: 0.05 s, not the default 0.5 s per test
        self.thread = threading.Thread(target=self.server.serve_forever, args=(0.05,), daemon=True)

    @property
    def url(self) -> str:
        """The stub's base URL (…/v1, as OpenAI-compatible servers publish it)."""
        return f"http://127.0.0.1:{self.server.server_address[1]}/v1"

    def __enter__(self) -> StubLLM:
        self.thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self.server.shutdown()
        self.server.server_close()
