"""LLM proposers behind spg.generalize's `Proposer` protocol.

Every answer is data: its code is read out (spg.llm.answers), validated by spg.lang's parser
(imports, attributes, unknown names ... are refused, with the reason sent to `log`), and, like
every candidate, validated again and verified by execution inside `spg.generalize.generalize`.
A refused or wrong answer leaves the library unchanged (learning fails with a message); the
symbolic proposer does not take over (choose it with --proposer symbolic).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Iterator, Mapping, Sequence

from spg.generalize.proposer import Candidate, DemoPlans
from spg.lang import ConceptDef
from spg.llm.answers import check_program, code_of
from spg.llm.client import ChatClient
from spg.llm.grammars import PROGRAM_DECODING
from spg.llm.prompts import generalize_messages, scene_graph_messages
from spg.llm.scene_graph import demo_relations

Log = Callable[[str], None]


def _call_text(name: str, params: Sequence[str], sizes: Sequence[int]) -> str:
    """name(n=4, objects=ObjSet_1), as in the paper's prompt."""
    args = [f"{p} = {s}" for p, s in zip(params, sizes)]
    return f"{name}({', '.join([*args, 'objects = ObjSet_1'])})"


def _execution(plan_text: str) -> str:
    """A plan as the paper's comma-separated execution line."""
    return ", ".join(part.strip() for part in plan_text.split(";") if part.strip())


def _ask(
    client: ChatClient,
    messages: list[dict[str, str]],
    name: str,
    library: Mapping[str, ConceptDef],
    attempts: int,
    log: Log,
    what: str,
) -> Iterator[Candidate]:
    """Ask `attempts` times; refuse what our validator refuses (logged), yield every answer's code."""
    for k in range(attempts):
        source = code_of(client.complete(messages, PROGRAM_DECODING))
        _, why = check_program(source, name, library)
        if why:
            log(f"{what} answer {k + 1} refused (never run): {why}")
        yield Candidate(source)


@dataclass(frozen=True)
class LLMProposer:
    """The paper's Generalize prompt: the best plan of every demonstration -> one program.

    client: the chat client; attempts: answers asked for (each one candidate); log: where
    refusals are reported.
    """

    client: ChatClient
    attempts: int = 1
    log: Log = field(default=lambda m: None, compare=False)

    def propose(
        self,
        sketch_name: str,
        size_param_names: Sequence[str],
        demos_with_plans: Sequence[DemoPlans],
        library: Mapping[str, ConceptDef],
    ) -> Iterator[Candidate]:
        """Candidates `def sketch_name(sizes..., objects)` from the LLM, one per attempt."""
        pairs = [
            (_call_text(sketch_name, size_param_names, dp.task.sizes), _execution(str(dp.plans[0])))
            for dp in demos_with_plans
            if dp.plans
        ]
        if not pairs:
            return
        messages = generalize_messages(sketch_name, size_param_names, pairs, library)
        yield from _ask(self.client, messages, sketch_name, library, self.attempts, self.log, "LLM")


@dataclass(frozen=True)
class SceneGraphProposer:
    """The paper's GPT-4 scene-graph baseline: relations of the demonstrations' keyframes -> program.

    It reads no plans (the baseline has no Plan stage); distractors are left out of the relations
    (the paper's assumption). Its candidates are validated and verified like every other.
    """

    client: ChatClient
    attempts: int = 1
    log: Log = field(default=lambda m: None, compare=False)

    def propose(
        self,
        sketch_name: str,
        size_param_names: Sequence[str],
        demos_with_plans: Sequence[DemoPlans],
        library: Mapping[str, ConceptDef],
    ) -> Iterator[Candidate]:
        """Candidates from the scene-graph prompt, one per attempt."""
        demos = [
            (dp.demo.instruction, demo_relations(dp.demo)) for dp in demos_with_plans if dp.demo is not None
        ]
        if not demos:
            return
        messages = scene_graph_messages(sketch_name, size_param_names, demos, library)
        yield from _ask(
            self.client, messages, sketch_name, library, self.attempts, self.log, "LLM scene-graph"
        )
