"""GrammarFilter on the REAL model (extra spg[llm-local]): the same greedy answers as llama.cpp's own
grammar sampler over the whole vocabulary, inside the grammar, and the whole-vocabulary pass taken
when none of the best tokens is allowed. Skips without the extra; fails under CI=true."""

from __future__ import annotations

import re

import pytest

from spg.llm.grammars import sketch_grammar
from spg.llm.local_model import MODELS, model_file
from spg.llm.prompts import sketch_messages
from spg.llm.serve import _gemma_format

from .test_local_model import need_extra


@pytest.fixture(scope="module")
def llama():
    need_extra()
    from llama_cpp import Llama

    path = model_file(MODELS["gemma3-270m"], say=lambda m: None)
    return Llama(model_path=str(path), n_ctx=1024, n_threads=1, n_threads_batch=1, verbose=False)


def _answer(llama, prompt: str, grammar, filt=None) -> str:
    from llama_cpp import LogitsProcessorList

    out = llama.create_completion(
        prompt,
        max_tokens=40,
        temperature=0.0,
        grammar=None if filt else grammar,
        logits_processor=LogitsProcessorList([filt]) if filt else None,
        stop=["<end_of_turn>"],
    )
    return str(out["choices"][0]["text"])


def test_the_filter_answers_what_the_whole_vocabulary_grammar_answers(llama):
    from llama_cpp import LlamaGrammar

    from spg.llm.grammar_sampling import GrammarFilter

    grammar = LlamaGrammar.from_string(sketch_grammar(), verbose=False)
    prompt = _gemma_format(sketch_messages("build a tower of size 3 using red cubes")).prompt
    reference = _answer(llama, prompt, grammar)
    filt = GrammarFilter(llama, grammar)
    fast = _answer(llama, prompt, grammar, filt)
    assert fast == reference
    call = fast.splitlines()[-1]
    assert re.fullmatch(
        r"[a-z][a-z0-9_]*\((?:[a-z][a-z0-9_]*=[1-9][0-9]?, ){1,3}objects=filter\('\w+', '\w+'\)\)", call
    )


def test_a_grammar_none_of_the_best_tokens_fits_takes_the_whole_vocabulary_pass(llama):
    from llama_cpp import LlamaGrammar

    from spg.llm.grammar_sampling import GrammarFilter

    grammar = LlamaGrammar.from_string('root ::= "Zq" "xj"', verbose=False)
    prompt = _gemma_format(sketch_messages("build a row of size 2")).prompt
    filt = GrammarFilter(llama, grammar, best=4)
    assert _answer(llama, prompt, grammar, filt) == "Zqxj"
    assert filt.full_passes >= 1


def test_install_routes_grammar_requests_through_the_filter_only(llama):
    from llama_cpp import LlamaGrammar

    from spg.llm.grammar_sampling import install

    seen: list[object] = []
    original = llama._init_sampler

    def spy(*args, **kwargs):
        seen.append((kwargs.get("grammar"), kwargs.get("logits_processor")))
        return original(*args, **kwargs)

    llama._init_sampler = spy
    try:
        install(llama)
        grammar = LlamaGrammar.from_string('root ::= "ok"', verbose=False)
        prompt = _gemma_format(sketch_messages("build a row of size 2")).prompt
        assert (
            llama.create_completion(prompt, max_tokens=4, temperature=0.0, grammar=grammar)["choices"][0][
                "text"
            ]
            == "ok"
        )
        llama.create_completion(prompt, max_tokens=1, temperature=0.0)
    finally:
        llama._init_sampler = original
    (g1, p1), (g2, p2) = seen
    assert g1 is None and p1 is not None and len(p1) == 1  # the grammar went into the filter
    assert g2 is None and p2 is None  # a free request is sampled as before
