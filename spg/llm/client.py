"""An OpenAI-compatible chat-completions client on the standard library (urllib.request).

POST ``{url}/chat/completions`` (or ``url`` itself when it already ends so) with
``{"model", "messages", "temperature", "max_tokens"}``; the key, when the environment variable
``SPG_LLM_API_KEY`` holds one, goes in ``Authorization: Bearer``. Every failure (unreachable
server, time-out, HTTP error, a body that is not a chat completion) is an LLMError whose message
names the URL and what went wrong.

Constrained decoding: a call may carry a `Decoding` (a GBNF grammar, or a JSON schema) that
llama.cpp's server turns into a grammar the sampler must follow. They travel as request fields
OpenAI's own API does not know (``grammar``; ``response_format`` with a ``schema``), so
``LLMConfig.constrain`` (default: the environment variable ``SPG_LLM_CONSTRAIN``, else auto) says
what to do: ``auto`` sends them and, when the server refuses the request (HTTP 400 or 422), asks
once more without them; ``on`` sends them and never retries; ``off`` never sends them. Whatever
the decoding, the answer is validated as before.
"""

from __future__ import annotations

import json
import os
import urllib.error
import urllib.request
from dataclasses import dataclass, field
from typing import Any, Mapping, Sequence

from spg.core.errors import SpgError

API_KEY_ENV = "SPG_LLM_API_KEY"
CONSTRAIN_ENV = "SPG_LLM_CONSTRAIN"
CONSTRAIN_MODES = ("auto", "on", "off")


class LLMError(SpgError):
    """The LLM backend could not answer (the message names the URL and the cause)."""


class _Refused(LLMError):
    """The server refused the request as malformed (HTTP 400 or 422)."""


@dataclass(frozen=True)
class LLMConfig:
    """Where and how to ask: base URL (e.g. http://127.0.0.1:8000/v1), model name, limits.

    timeout: seconds to wait for one answer; temperature: sampling temperature; max_tokens:
    longest answer (None: each call's own limit, a few dozen tokens for a sketch, a few hundred
    for a program); api_key: the key (default: the SPG_LLM_API_KEY environment variable, or
    none); constrain: auto | on | off, whether calls send their grammar (see the module doc;
    default $SPG_LLM_CONSTRAIN, else auto).
    """

    url: str
    model: str
    timeout: float = 300.0  # a small local model on 2 busy CPU cores can take minutes on a long prompt
    temperature: float = 0.0
    max_tokens: int | None = None
    api_key: str | None = None
    constrain: str = field(default_factory=lambda: os.environ.get(CONSTRAIN_ENV) or "auto")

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
class Decoding:
    """How one call's answer is decoded: a token limit, a GBNF grammar or a JSON schema, and the stop
    strings that end the answer early (OpenAI's ``stop``: the text where a few-shot prompt's next
    example would begin, so a model that runs on is cut after its one answer)."""

    max_tokens: int = 1024
    grammar: str | None = None
    json_schema: Mapping[str, Any] | None = None
    stop: tuple[str, ...] = ()

    def fields(self) -> dict[str, object]:
        """The constraint's request fields (llama.cpp's server: ``grammar``, ``response_format``)."""
        if self.grammar is not None:
            return {"grammar": self.grammar}
        if self.json_schema is not None:
            return {"response_format": {"type": "json_object", "schema": dict(self.json_schema)}}
        return {}


FREE = Decoding()


@dataclass(frozen=True)
class ChatClient:
    """Sends chat messages, returns the first choice's text."""

    config: LLMConfig

    def complete(self, messages: Sequence[Message], decoding: Decoding = FREE) -> str:
        """The model's answer to `messages` (role/content dicts), or LLMError."""
        cfg = self.config
        if not cfg.url.startswith(("http://", "https://")):
            raise LLMError(f"--llm-url: expected an http(s) URL, got {cfg.url!r}")
        if not cfg.model:
            raise LLMError("--llm-model: give the model name the server expects")
        if cfg.constrain not in CONSTRAIN_MODES:
            raise LLMError(
                f"{CONSTRAIN_ENV}: expected one of {', '.join(CONSTRAIN_MODES)}, got {cfg.constrain!r}"
            )
        body: dict[str, object] = {
            "model": cfg.model,
            "messages": [dict(m) for m in messages],
            "temperature": cfg.temperature,
            "max_tokens": cfg.max_tokens if cfg.max_tokens is not None else decoding.max_tokens,
        }
        if decoding.stop:
            body["stop"] = list(decoding.stop)  # a standard field: sent whatever `constrain` says
        extra = decoding.fields() if cfg.constrain != "off" else {}
        if not extra:
            return self._post(body)
        try:
            return self._post({**body, **extra})
        except _Refused:
            if cfg.constrain == "on":
                raise
        return self._post(body)  # auto: this server refuses the grammar fields; ask plainly

    def _post(self, payload: Mapping[str, object]) -> str:
        """POST one request; the answer's text, or LLMError (_Refused for HTTP 400/422)."""
        return _content(self._exchange(payload), self.config.endpoint)

    def _exchange(self, payload: Mapping[str, object]) -> Any:
        """POST one request; the answer's JSON body, or LLMError (_Refused for HTTP 400/422)."""
        cfg = self.config
        body = json.dumps(payload).encode()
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
            kind = _Refused if err.code in (400, 422) else LLMError
            raise kind(
                f"{cfg.endpoint}: HTTP {err.code} {err.reason}" + (f": {detail}" if detail else "")
            ) from None
        except TimeoutError:
            raise LLMError(f"{cfg.endpoint}: no answer within {cfg.timeout:g} s") from None
        except urllib.error.URLError as err:
            raise LLMError(f"{cfg.endpoint}: cannot reach the LLM server ({err.reason})") from None
        try:
            return json.loads(raw)
        except ValueError:
            raise LLMError(f"{cfg.endpoint}: the answer is not JSON") from None


def _content(data: Any, endpoint: str) -> str:
    """choices[0].message.content of a chat-completion body, or LLMError."""
    try:
        content = data["choices"][0]["message"]["content"]
    except (KeyError, IndexError, TypeError):
        raise LLMError(f"{endpoint}: field choices[0].message.content missing from the answer") from None
    if not isinstance(content, str):
        raise LLMError(f"{endpoint}: field choices[0].message.content is not text")
    return content
