"""The chat-completions client against the STUB server: request shape, key, and every failure."""

import pytest

from spg.llm.client import ChatClient, LLMConfig, LLMError


def test_answer_text_and_request_shape(stub_llm, monkeypatch):
    monkeypatch.setenv("SPG_LLM_API_KEY", "sk-test-123")
    stub_llm.answers.append("hello")
    text = ChatClient(LLMConfig(stub_llm.url, "stub-model")).complete([{"role": "user", "content": "hi"}])
    assert text == "hello"
    req = stub_llm.requests[0]
    assert req["path"] == "/v1/chat/completions"
    assert req["headers"]["Authorization"] == "Bearer sk-test-123"
    assert req["body"]["model"] == "stub-model"
    assert req["body"]["messages"] == [{"role": "user", "content": "hi"}]


def test_no_key_no_authorization_header(stub_llm, monkeypatch):
    monkeypatch.delenv("SPG_LLM_API_KEY", raising=False)
    stub_llm.answers.append("x")
    ChatClient(LLMConfig(stub_llm.url, "m")).complete([{"role": "user", "content": "q"}])
    assert "Authorization" not in stub_llm.requests[0]["headers"]


def test_http_error_is_named(stub_llm):
    stub_llm.status = 500
    with pytest.raises(LLMError, match=r"HTTP 500.*stub failure"):
        ChatClient(LLMConfig(stub_llm.url, "m")).complete([{"role": "user", "content": "q"}])


def test_not_a_chat_completion(stub_llm):
    stub_llm.raw = b'{"choices": []}'
    with pytest.raises(LLMError, match=r"choices\[0\]\.message\.content missing"):
        ChatClient(LLMConfig(stub_llm.url, "m")).complete([{"role": "user", "content": "q"}])
    stub_llm.raw = b"<html>"
    with pytest.raises(LLMError, match="not JSON"):
        ChatClient(LLMConfig(stub_llm.url, "m")).complete([{"role": "user", "content": "q"}])


def test_timeout(stub_llm):
    stub_llm.delay = 1.0
    with pytest.raises(LLMError, match=r"no answer within 0.2 s"):
        ChatClient(LLMConfig(stub_llm.url, "m", timeout=0.2)).complete([{"role": "user", "content": "q"}])


def test_unreachable_server_and_bad_url():
    with pytest.raises(LLMError, match="cannot reach the LLM server"):
        ChatClient(LLMConfig("http://127.0.0.1:9/v1", "m", timeout=2)).complete(
            [{"role": "user", "content": "q"}]
        )
    with pytest.raises(LLMError, match="expected an http"):
        ChatClient(LLMConfig("file:///etc/passwd", "m")).complete([])
