"""Proposers by name: what `spg learn|curriculum --proposer` offers.

`symbolic` (the default, offline) and the LLM backends, which need `--llm-url` and `--llm-model`
(the key comes from the environment variable SPG_LLM_API_KEY).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

from spg.core.errors import BadInputError
from spg.generalize.proposer import Proposer, SymbolicProposer
from spg.llm.client import ChatClient, LLMConfig
from spg.llm.proposer import LLMProposer, SceneGraphProposer

Log = Callable[[str], None]


@dataclass(frozen=True)
class ProposerOptions:
    """What a proposer may need: the LLM endpoint (None offline), answers per concept, a log."""

    llm: LLMConfig | None = None
    attempts: int = 1
    log: Log = field(default=lambda m: None, compare=False)


@dataclass(frozen=True)
class ProposerSpec:
    """A registered proposer: a description, whether it needs an LLM, and its factory."""

    description: str
    needs_llm: bool
    make: Callable[[ProposerOptions], Proposer]


def _client(options: ProposerOptions) -> ChatClient:
    """The chat client of the options (the registry checks needs_llm before calling)."""
    assert options.llm is not None
    return ChatClient(options.llm)


PROPOSERS: dict[str, ProposerSpec] = {
    "symbolic": ProposerSpec(
        "loop induction over the plans, affine in the size (offline)", False, lambda o: SymbolicProposer()
    ),
    "llm": ProposerSpec(
        "the paper's Generalize prompt (plans -> program) to an OpenAI-compatible LLM",
        True,
        lambda o: LLMProposer(_client(o), o.attempts, o.log),
    ),
    "llm-scene-graph": ProposerSpec(
        "the paper's GPT-4 baseline prompt (scene-graph relations of the keyframes -> program)",
        True,
        lambda o: SceneGraphProposer(_client(o), o.attempts, o.log),
    ),
}


class ProposerError(BadInputError):
    """An unknown proposer name, or an LLM proposer without --llm-url/--llm-model."""


def make_proposer(name: str, options: ProposerOptions = ProposerOptions()) -> Proposer:
    """The named proposer, or ProposerError saying what is missing."""
    spec = PROPOSERS.get(name.lower())
    if spec is None:
        raise ProposerError(f"--proposer: unknown proposer {name!r} (choose {', '.join(PROPOSERS)})")
    if spec.needs_llm and (options.llm is None or not options.llm.url or not options.llm.model):
        raise ProposerError(f"--proposer {name}: give --llm-url URL and --llm-model NAME")
    return spec.make(options)
