"""The paper's prompts (App. "Prompting Strategy and Examples"), written for our program language.

* ``sketch_messages``: Task Sketch Generation (instruction -> signature), few-shot as in the paper.
* ``generalize_messages``: "Generalizing through multiple plans": every demonstration's call and
  its best grounded plan, and the request for one general function; the paper's note that some
  executions may be partially wrong is kept.
* ``scene_graph_messages``: the LLM (GPT-4) baseline: primitives, the library's programs, an
  in-context example, and the current task as symbolic spatial relations per intermediate scene.
"""

from __future__ import annotations

from typing import Mapping, Sequence

from spg.lang import ConceptDef

PRIMITIVES = (
    "filter(color, shape) -> objects; move_head(dir) with dir in 'right', 'left', 'back', 'front', 'top'; "
    "keep_at_head(obj=objects) places the first object of the set at the head; store_head(); reset_head()"
)
LANGUAGE_RULES = (
    "Write only a Python function in this restricted language: for loops over range(...), if, integer "
    "arithmetic, calls to the primitives and to the library's concepts. No imports, no attributes, no "
    "while, no other names. A call to a concept restores the head afterwards."
)
SYSTEM = "You write programs for a block-building robot. Answer with code only."

SKETCH_EXAMPLES = (
    ("Construct a tower of height 3 with yellow cubes", "tower(height=3, objects=filter('yellow', 'cube'))"),
    ("Build a row of 5 red dice", "row(length=5, objects=filter('red', 'dice'))"),
    ("make a rewot of size four using blue legos", "rewot(size=4, objects=filter('blue', 'lego'))"),
)


def sketch_messages(instruction: str) -> list[dict[str, str]]:
    """Ask for the task sketch of an instruction: one call `concept(size=N, objects=filter(c, s))`."""
    lines = [
        "# function signature of the available functions",
        "filter(color, shape)  # the objects of that colour and shape ('any' when not said)",
        "# every structure is called as name(size..., objects=filter(color, shape))",
        "",
        "# examples:",
    ]
    for text, call in SKETCH_EXAMPLES:
        lines += [f"# instruction: {text}", call]
    lines += ["", f"# current task: {instruction}", "# answer with the one call only"]
    return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": "\n".join(lines)}]


def _library_text(library: Mapping[str, ConceptDef]) -> str:
    """The library's programs, for the prompt."""
    return "\n\n".join(c.source.strip() for c in library.values()) or "# (empty: primitives only)"


def generalize_messages(
    name: str,
    params: Sequence[str],
    calls_and_plans: Sequence[tuple[str, str]],
    library: Mapping[str, ConceptDef],
) -> list[dict[str, str]]:
    """Ask for `def name(params, objects)` generalising (call, execution) pairs of the demonstrations."""
    lines = [
        "# primitive operators: " + PRIMITIVES,
        "# learnt structures (library):",
        _library_text(library),
        "",
    ]
    for call, execution in calls_and_plans:
        lines += [f"# Function Call: {call}", f"# Execution: {execution}"]
    sig = ", ".join([*params, "objects"])
    lines += [
        "",
        "# Write the function definition, which generalizes the above executions. Note that some of the "
        "executions can be partially wrong. " + LANGUAGE_RULES,
        "```python",
        f"def {name}({sig}):",
        "```",
    ]
    return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": "\n".join(lines)}]


def scene_graph_messages(
    name: str,
    params: Sequence[str],
    demos: Sequence[tuple[str, Sequence[Sequence[str]]]],
    library: Mapping[str, ConceptDef],
) -> list[dict[str, str]]:
    """The paper's LLM baseline prompt: per demonstration (instruction, relations per scene) -> a function."""
    lines = [
        "# Consider a block world domain. Given a structure creation task along with intermediate scenes "
        "complete a general Python function for it. The function should be in terms of primitive operators "
        "and already learnt structures that are present in the program library. Enclose the function within "
        "backticks (```). " + LANGUAGE_RULES,
        "",
        "primitive_operators = [keep_at_head, move_head, store_head, reset_head]  # " + PRIMITIVES,
        "# this would be our program library",
        _library_text(library),
        "",
        "# the example task",
        "Example task:- Place all the objects to the right of each other.",
        "Final state :- [right(1, 0), right(2, 1), right(3, 2)]",
        "Intermediate scenes :-",
        "Scene 0 = []",
        "Scene 1 = []",
        "Scene 2 = [right(1, 0)]",
        "Scene 3 = [right(1, 0), right(2, 1)]",
        "Scene 4 = [right(1, 0), right(2, 1), right(3, 2)]",
        "Python function :-",
        "```python",
        "def placing_all_right(size, objects):",
        "    for i in range(size):",
        "        keep_at_head(obj=objects)",
        "        move_head(dir='right')",
        "```",
        "# The current task for which program needs to be found",
    ]
    for instruction, scenes in demos:
        lines += [
            f"Current task:- {instruction}",
            f"Final state :- [{', '.join(scenes[-1]) if scenes else ''}]",
            "Intermediate scenes :-",
        ]
        lines += [f"Scene {k} = [{', '.join(rel)}]" for k, rel in enumerate(scenes)]
    sig = ", ".join([*params, "objects"])
    lines += ["Python function :-", "```python", f"def {name}({sig}):", "??", "```"]
    return [{"role": "system", "content": SYSTEM}, {"role": "user", "content": "\n".join(lines)}]
