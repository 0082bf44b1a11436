"""The LLM proposers, registered in spg.generalize's PROPOSERS (`--proposer llm|llm-scene-graph`).

Importing this module registers them; the learn and curriculum commands import it, so the CLI
lists them beside `symbolic`. Both need `--llm-url` and `--llm-model`.
"""

from __future__ import annotations

from spg.core.errors import BadInputError
from spg.generalize.proposer import PROPOSERS, Proposer, ProposerOptions
from spg.llm.client import ChatClient, LLMConfig
from spg.llm.proposer import LLMProposer, SceneGraphProposer


class ProposerError(BadInputError):
    """An LLM proposer chosen without --llm-url / --llm-model (exit 2)."""


def _client(options: ProposerOptions, name: str) -> ChatClient:
    """The chat client of the options, or ProposerError naming the missing flags."""
    if not options.llm_url or not options.llm_model:
        raise ProposerError(f"--proposer {name}: give --llm-url URL and --llm-model NAME")
    return ChatClient(LLMConfig(options.llm_url, options.llm_model))


@PROPOSERS.register("llm")
def llm_proposer(options: ProposerOptions) -> Proposer:
    """The paper's Generalize prompt (each demonstration's call and best plan -> program)."""
    return LLMProposer(_client(options, "llm"), options.attempts, options.log)


@PROPOSERS.register("llm-scene-graph")
def scene_graph_proposer(options: ProposerOptions) -> Proposer:
    """The paper's GPT-4 baseline prompt (keyframe relations -> program)."""
    return SceneGraphProposer(_client(options, "llm-scene-graph"), options.attempts, options.log)


def make_proposer(name: str, options: ProposerOptions = ProposerOptions()) -> Proposer:
    """The registered proposer `name` built from the options (UnknownNameError lists the choices)."""
    return PROPOSERS.get(name.lower())(options)
