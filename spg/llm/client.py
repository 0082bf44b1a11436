"""An OpenAI-compatible chat-completions client on the standard library (urllib.request).

POST ``{url}/chat/completions`` (or ``url`` itself when it already ends so) with
``{"model", "messages", "temperature", "max_tokens"}``; the key, when the environment variable
``SPG_LLM_API_KEY`` holds one, goes in ``Authorization: Bearer``. Every failure (unreachable
server, time-out, HTTP error, a body that is not a chat completion) is an LLMError whose message
names the URL and what went wrong.
"""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.request
from dataclasses import dataclass
from typing import Mapping, Sequence

from spg.core.errors import SpgError

API_KEY_ENV = "SPG_LLM_API_KEY"


class LLMError(SpgError):
    """The LLM backend could not answer (the message names the URL and the cause)."""


@dataclass(frozen=True)
class LLMConfig:
    """Where and how to ask: base URL (e.g. http://127.0.0.1:8000/v1), model name, limits.

    timeout: seconds to wait for one answer; temperature: sampling temperature; max_tokens:
    longest answer; api_key: the key (default: the SPG_LLM_API_KEY environment variable, or none).
    """

    url: str
    model: str
    timeout: float = 60.0
    temperature: float = 0.0
    max_tokens: int = 1024
    api_key: str | None = None

    @property
    def endpoint(self) -> str:
        """The chat-completions URL."""
        base = self.url.rstrip("/")
        return base if base.endswith("/chat/completions") else base + "/chat/completions"

    def key(self) -> str | None:
        """The API key: given, or from the environment, or None."""
        return self.api_key if self.api_key is not None else os.environ.get(API_KEY_ENV) or None


Message = Mapping[str, str]


@dataclass(frozen=True)
class ChatClient:
    """Sends chat messages, returns the first choice's text."""

    config: LLMConfig

    def complete(self, messages: Sequence[Message]) -> str:
        """The model's answer to `messages` (role/content dicts), or LLMError."""
        cfg = self.config
        if not cfg.url.startswith(("http://", "https://")):
            raise LLMError(f"--llm-url: expected an http(s) URL, got {cfg.url!r}")
        if not cfg.model:
            raise LLMError("--llm-model: give the model name the server expects")
        body = json.dumps(
            {
                "model": cfg.model,
                "messages": [dict(m) for m in messages],
                "temperature": cfg.temperature,
                "max_tokens": cfg.max_tokens,
            }
        ).encode()
        headers = {"Content-Type": "application/json", "Accept": "application/json"}
        key = cfg.key()
        if key:
            headers["Authorization"] = f"Bearer {key}"
        req = urllib.request.Request(cfg.endpoint, data=body, headers=headers, method="POST")
        try:
            with urllib.request.urlopen(req, timeout=cfg.timeout) as resp:  # noqa: S310 - http(s) checked above
                raw = resp.read()
        except urllib.error.HTTPError as err:
            detail = err.read()[:300].decode("utf-8", "replace").strip()
            raise LLMError(
                f"{cfg.endpoint}: HTTP {err.code} {err.reason}" + (f": {detail}" if detail else "")
            ) from None
        except TimeoutError:
            raise LLMError(f"{cfg.endpoint}: no answer within {cfg.timeout:g} s") from None
        except urllib.error.URLError as err:
            raise LLMError(f"{cfg.endpoint}: cannot reach the LLM server ({err.reason})") from None
        return _answer_text(raw, cfg.endpoint)


def _answer_text(raw: bytes, endpoint: str) -> str:
    """choices[0].message.content of a chat-completion body, or LLMError."""
    try:
        data = json.loads(raw)
    except ValueError:
        raise LLMError(f"{endpoint}: the answer is not JSON") from None
    try:
        content = data["choices"][0]["message"]["content"]
    except (KeyError, IndexError, TypeError):
        raise LLMError(f"{endpoint}: field choices[0].message.content missing from the answer") from None
    if not isinstance(content, str):
        raise LLMError(f"{endpoint}: field choices[0].message.content is not text")
    return content
