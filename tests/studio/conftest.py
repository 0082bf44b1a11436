"""A studio served on a free port of 127.0.0.1, learning with the analytic planner (fast, deterministic)."""

from __future__ import annotations

import json
import urllib.error
import urllib.request
from pathlib import Path
from typing import Any, Iterator

import pytest

from spg.studio.api import Studio, StudioConfig
from spg.studio.server import StudioServer


@pytest.fixture
def studio_url(tmp_path: Path) -> Iterator[str]:
    """The URL of a fresh studio whose workspace and library are in tmp_path."""
    with StudioServer(
        Studio(StudioConfig(tmp_path / "ws", tmp_path / "ws" / "library.json")), port=0
    ) as server:
        yield server.url


def call(url: str, method: str = "GET", body: Any = None, raw: bytes | None = None) -> tuple[int, Any]:
    """(HTTP status, decoded JSON) of one request with the standard library's client."""
    data = raw if raw is not None else (json.dumps(body).encode() if body is not None else None)
    req = urllib.request.Request(url, data=data, method=method, headers={"Content-Type": "application/json"})
    try:
        with urllib.request.urlopen(req, timeout=120) as res:
            return res.status, json.loads(res.read())
    except urllib.error.HTTPError as err:
        return err.code, json.loads(err.read())
