"""The chat-completions client against the STUB server: request shape, key, and every failure."""

import pytest

from spg.llm.client import ChatClient, Decoding, LLMConfig, LLMError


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


GRAMMAR = Decoding(max_tokens=20, grammar='root ::= "x"')
SCHEMA = Decoding(max_tokens=30, json_schema={"type": "object"})


def test_decoding_fields_and_token_limit(stub_llm):
    stub_llm.answers += ["x", "{}", "free"]
    client = ChatClient(LLMConfig(stub_llm.url, "m"))
    client.complete([{"role": "user", "content": "q"}], GRAMMAR)
    client.complete([{"role": "user", "content": "q"}], SCHEMA)
    client.complete([{"role": "user", "content": "q"}])
    g, j, f = (r["body"] for r in stub_llm.requests)
    assert g["grammar"] == 'root ::= "x"' and g["max_tokens"] == 20 and "response_format" not in g
    assert (
        j["response_format"] == {"type": "json_object", "schema": {"type": "object"}}
        and j["max_tokens"] == 30
    )
    assert "grammar" not in f and "response_format" not in f and f["max_tokens"] == 1024
    assert g["temperature"] == 0.0


def test_constrain_off_sends_no_grammar_and_config_limit_wins(stub_llm):
    stub_llm.answers.append("x")
    ChatClient(LLMConfig(stub_llm.url, "m", constrain="off", max_tokens=7)).complete([], GRAMMAR)
    body = stub_llm.requests[0]["body"]
    assert "grammar" not in body and body["max_tokens"] == 7


def test_stop_strings_are_sent_whatever_constrain_says_and_only_when_given(stub_llm):
    stub_llm.answers += ["x", "x", "x"]
    stopping = Decoding(max_tokens=20, grammar='root ::= "x"', stop=("\n#", "\nInstruction"))
    ChatClient(LLMConfig(stub_llm.url, "m", constrain="off")).complete([], stopping)
    ChatClient(LLMConfig(stub_llm.url, "m", constrain="on")).complete([], stopping)
    ChatClient(LLMConfig(stub_llm.url, "m")).complete([], GRAMMAR)
    off, on, none = (r["body"] for r in stub_llm.requests)
    assert off["stop"] == on["stop"] == ["\n#", "\nInstruction"] and "grammar" not in off
    assert "stop" not in none


def test_auto_asks_again_without_the_grammar_when_the_server_refuses_it(stub_llm):
    stub_llm.refuse_fields = {"grammar"}
    stub_llm.answers.append("plain answer")
    text = ChatClient(LLMConfig(stub_llm.url, "m")).complete([], GRAMMAR)
    assert text == "plain answer"
    assert ["grammar" in r["body"] for r in stub_llm.requests] == [True, False]


def test_constrain_on_does_not_retry(stub_llm):
    stub_llm.refuse_fields = {"grammar"}
    with pytest.raises(LLMError, match="HTTP 400"):
        ChatClient(LLMConfig(stub_llm.url, "m", constrain="on")).complete([], GRAMMAR)
    assert len(stub_llm.requests) == 1


def test_server_errors_are_not_retried_without_the_grammar(stub_llm):
    stub_llm.status = 500
    with pytest.raises(LLMError, match="HTTP 500"):
        ChatClient(LLMConfig(stub_llm.url, "m")).complete([], GRAMMAR)
    assert len(stub_llm.requests) == 1


def test_unknown_constrain_mode():
    with pytest.raises(LLMError, match="SPG_LLM_CONSTRAIN: expected one of auto, on, off"):
        ChatClient(LLMConfig("http://127.0.0.1:9/v1", "m", constrain="maybe")).complete([])


def test_constrain_from_the_environment(stub_llm, monkeypatch):
    monkeypatch.setenv("SPG_LLM_CONSTRAIN", "off")
    stub_llm.answers.append("x")
    ChatClient(LLMConfig(stub_llm.url, "m")).complete([], GRAMMAR)
    assert "grammar" not in stub_llm.requests[0]["body"]
