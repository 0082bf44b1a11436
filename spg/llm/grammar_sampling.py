"""Grammar-constrained sampling that checks the model's best tokens first (llama.cpp's own fast path).

llama-cpp-python puts llama.cpp's grammar sampler in its sampler chain, where it tests every token
of the vocabulary at every step: Gemma's vocabulary has 262,144 tokens, so a constrained answer
cost about ten times an unconstrained one here (a 17-token Sketch answer: 71 s against 19 s for 48
free tokens, measured on this machine under load). llama.cpp's own server (common/sampling.cpp)
avoids that: it samples first and runs the grammar on the whole vocabulary only when the chosen
token is not grammatical. `GrammarFilter` does the same with the same grammar sampler
(``llama_sampler_init_grammar``): the grammar judges the `best` highest-scoring tokens, and only
when it rejects all of them, the whole vocabulary; every token it does not allow gets -inf, so
the chain's next sampler (greedy at temperature 0) picks among allowed tokens only, as before.
The answer is the one the full-vocabulary grammar gives whenever the top-scoring allowed token
is among the best `best` (always, for greedy decoding: the best allowed token is then the best
of the survivors).

`install(llama)` makes one loaded ``llama_cpp.Llama`` use it for every request that carries a
grammar (``grammar`` or a JSON schema; `spg llm serve` installs it). The filter is a logits
processor (llama-cpp-python's public hook), so it sees the tokens generated so far and feeds
each one to its grammar before judging the next.
"""

from __future__ import annotations

import ctypes
from typing import Any

import numpy as np
import numpy.typing as npt

BEST = 64  # tokens the grammar judges first at each step
# llama.cpp's llama_token_data {int32 id; float logit; float p}, as a numpy record
_TOKEN_DATA = np.dtype([("id", np.intc), ("logit", np.single), ("p", np.single)], align=True)


class GrammarFilter:
    """A logits processor: -inf for every token `grammar` (a llama_cpp.LlamaGrammar) does not allow next."""

    def __init__(self, llama: Any, grammar: Any, best: int = BEST):
        from llama_cpp import llama_cpp as C

        self._c = C
        self.best = best
        self._sampler = C.llama_sampler_init_grammar(
            llama._model.vocab, grammar._grammar.encode("utf-8"), grammar._root.encode("utf-8")
        )
        if not self._sampler:
            raise ValueError("llama.cpp refused the grammar")
        self._start: int | None = None  # prompt length: tokens after it are the answer so far
        self._fed = 0
        self.full_passes = 0  # steps where no best token was allowed (the whole vocabulary judged)

    def __del__(self) -> None:
        sampler, self._sampler = getattr(self, "_sampler", None), None
        if sampler:
            self._c.llama_sampler_free(sampler)

    def _judge(self, ids: npt.NDArray[np.intc], logits: npt.NDArray[np.single]) -> npt.NDArray[np.single]:
        """The logits of `ids` after the grammar sampler: -inf where not allowed."""
        c = self._c
        buf = np.zeros(len(ids), dtype=_TOKEN_DATA)
        buf["id"], buf["logit"] = ids, logits
        arr = c.llama_token_data_array(
            data=buf.ctypes.data_as(c.llama_token_data_p), size=len(ids), selected=-1, sorted=False
        )
        c.llama_sampler_apply(self._sampler, ctypes.byref(arr))
        return np.array(buf["logit"], dtype=np.single)

    def __call__(
        self, input_ids: npt.NDArray[np.intc], scores: npt.NDArray[np.single]
    ) -> npt.NDArray[np.single]:
        if self._start is None:
            self._start = len(input_ids)
        for token in input_ids[self._start + self._fed :].tolist():  # the tokens chosen since the last step
            self._c.llama_sampler_accept(self._sampler, int(token))
            self._fed += 1
        k = min(self.best, len(scores))
        best = np.argpartition(-scores, k - 1)[:k].astype(np.intc)
        judged = self._judge(best, scores[best])
        allowed = np.isfinite(judged)
        out = np.full_like(scores, -np.inf)
        if allowed.any():
            out[best[allowed]] = judged[allowed]
            return out
        self.full_passes += 1
        every = np.arange(len(scores), dtype=np.intc)
        return self._judge(every, scores)


def install(llama: Any, best: int = BEST) -> None:
    """Make `llama` (a loaded llama_cpp.Llama) sample grammar-constrained requests through GrammarFilter."""
    from llama_cpp import LogitsProcessorList

    original = llama._init_sampler

    def init_sampler(*args: Any, grammar: Any = None, logits_processor: Any = None, **kwargs: Any) -> Any:
        if grammar is None:
            return original(*args, logits_processor=logits_processor, **kwargs)
        processors = LogitsProcessorList([*(logits_processor or []), GrammarFilter(llama, grammar, best)])
        return original(*args, grammar=None, logits_processor=processors, **kwargs)

    llama._init_sampler = init_sampler
