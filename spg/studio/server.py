"""The studio's HTTP server: the page and its static files, and the JSON API (`spg.studio.api`).

Python's standard `http.server` (ThreadingHTTPServer), bound to 127.0.0.1 only. Static files come
from the package (`spg/studio/static`, three.js vendored there), never from a CDN. Errors are JSON
`{"error": message}` with a status that follows the CLI's exit codes: 400 bad input, 404 unknown
concept, 422 cannot be done or could not learn, 500 a bug of ours.
"""

from __future__ import annotations

import json
import mimetypes
import threading
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from importlib import resources
from importlib.resources.abc import Traversable
from typing import Any, Callable

from spg.core.errors import BadInputError, SpgError, UnknownConceptError
from spg.studio.api import Json, Studio

HOST = "127.0.0.1"
MAX_BODY = 1 << 20  # bytes: the largest request body accepted

STATIC_TYPES = {".html": "text/html", ".js": "text/javascript", ".css": "text/css", ".png": "image/png"}


def static_root() -> Traversable:
    """The packaged static folder."""
    return resources.files("spg.studio").joinpath("static")


def status_of(err: Exception) -> int:
    """The HTTP status of an error raised by the API (after the CLI's exit codes)."""
    if isinstance(err, UnknownConceptError):
        return 404
    if isinstance(err, BadInputError):
        return 400
    if isinstance(err, SpgError):
        return 422  # could not learn, cannot be done
    return 400 if isinstance(err, ValueError) else 500


def make_handler(studio: Studio, log: Callable[[str], None]) -> type[BaseHTTPRequestHandler]:
    """A request handler class bound to one studio."""
    get_routes: dict[str, Callable[[], Json]] = {
        "/api/world": studio.world,
        "/api/demos": studio.demos,
        "/api/library": studio.library,
    }
    post_routes: dict[str, Callable[[Any], Json]] = {
        "/api/demos": studio.save_demo,
        "/api/learn": studio.learn,
        "/api/run": studio.run,
    }

    class Handler(BaseHTTPRequestHandler):
        """Routes GET/POST requests to the static files and the API."""

        server_version = "spg-studio"

        def log_message(self, format: str, *args: Any) -> None:  # noqa: A002 (the base class's name)
            """Request lines go to the studio's log, not to stderr."""
            log(format % args)

        def _send(self, status: int, body: bytes, kind: str) -> None:
            """One complete response."""
            self.send_response(status)
            self.send_header("Content-Type", kind)
            self.send_header("Content-Length", str(len(body)))
            self.send_header("Cache-Control", "no-store")
            self.end_headers()
            self.wfile.write(body)

        def _json(self, status: int, data: Json) -> None:
            """A JSON response."""
            self._send(status, json.dumps(data).encode(), "application/json")

        def _call(self, fn: Callable[[], Json]) -> None:
            """Run an API function; its errors become JSON errors with the matching status."""
            try:
                self._json(200, fn())
            except Exception as err:  # the page shows the message; a bug is logged too
                status = status_of(err)
                if status == 500:
                    log(f"internal error ({type(err).__name__}): {err}")
                self._json(status, {"error": str(err)})

        def do_GET(self) -> None:
            """The page, a static file, or a GET route of the API."""
            path = self.path.split("?", 1)[0]
            if path in get_routes:
                self._call(get_routes[path])
                return
            name = "index.html" if path == "/" else path.removeprefix("/static/")
            parts = name.split("/")
            if path != "/" and not path.startswith("/static/") or any(p in ("", ".", "..") for p in parts):
                self._json(404, {"error": f"no such page: {path}"})
                return
            node = static_root()
            for p in parts:
                node = node.joinpath(p)
            if not node.is_file():
                self._json(404, {"error": f"no such file: {path}"})
                return
            suffix = "." + name.rsplit(".", 1)[-1]
            kind = STATIC_TYPES.get(suffix) or mimetypes.guess_type(name)[0] or "application/octet-stream"
            self._send(200, node.read_bytes(), kind)

        def do_POST(self) -> None:
            """A POST route of the API, with a JSON body."""
            path = self.path.split("?", 1)[0]
            if path not in post_routes:
                self._json(404, {"error": f"no such API route: POST {path}"})
                return
            size = int(self.headers.get("Content-Length") or 0)
            if size > MAX_BODY:
                self._json(413, {"error": f"request body over {MAX_BODY} bytes"})
                return
            raw = self.rfile.read(size)
            try:
                data = json.loads(raw or b"{}")
            except (json.JSONDecodeError, UnicodeDecodeError) as err:
                self._json(400, {"error": f"POST {path}: the body is not valid JSON: {err}"})
                return
            self._call(lambda: post_routes[path](data))

    return Handler


class StudioServer:
    """The studio served on 127.0.0.1 from a background thread (port 0: any free port)."""

    def __init__(self, studio: Studio, port: int = 8765, log: Callable[[str], None] = lambda m: None) -> None:
        try:
            self.httpd = ThreadingHTTPServer((HOST, port), make_handler(studio, log))
        except OSError as err:
            raise BadInputError(
                f"--port {port}: cannot listen on {HOST}:{port} ({err.strerror or err})"
            ) from None
        self.httpd.daemon_threads = True
        self._thread: threading.Thread | None = None

    @property
    def url(self) -> str:
        """The page's address."""
        return f"http://{HOST}:{self.httpd.server_address[1]}/"

    def start(self) -> StudioServer:
        """Serve from a background thread."""
        self._thread = threading.Thread(
            target=self.httpd.serve_forever, args=(0.05,), name="spg-studio", daemon=True
        )
        self._thread.start()
        return self

    def serve_forever(self) -> None:
        """Serve in this thread until interrupted."""
        self.httpd.serve_forever()

    def close(self) -> None:
        """Stop serving and release the port."""
        if self._thread is not None:
            self.httpd.shutdown()
            self._thread.join()
        self.httpd.server_close()

    def __enter__(self) -> StudioServer:
        """Start serving in the background."""
        return self.start()

    def __exit__(self, *exc: object) -> None:
        """Stop serving."""
        self.close()
