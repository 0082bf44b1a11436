"""The search variants of the plan search (paper §4.2 and its "MCTS Variants" figure), by name.

A variant says which actions the search may take and whether it searches at all; `SearchConfig`
names one and `MCTS` reads its flags. Register a new one with `SEARCH_VARIANTS.register`.
"""

from __future__ import annotations

from dataclasses import dataclass

from spg.core.registry import Registry


@dataclass(frozen=True)
class SearchVariant:
    """One variant of the plan search.

    macros: the library's concepts are actions (A_c) besides the primitives (A_p).
    pruned: A_p is pruned to the one primitive the policy pi proposes per state.
    tree: a tree search (MCTS); False follows the policy's primitive greedily, one plan only.
    doc: one line for help texts.
    """

    name: str
    macros: bool
    pruned: bool
    tree: bool
    doc: str = ""


SEARCH_VARIANTS: Registry[SearchVariant] = Registry("search variant")
for _v in (
    SearchVariant("mcts+l+p", True, True, True, "library concepts plus the one primitive pi proposes (ours)"),
    SearchVariant("mcts+l-p", True, False, True, "library concepts plus every primitive (no pruning)"),
    SearchVariant("mcts-l+p", False, True, False, "no search: follow pi's primitive greedily"),
):
    SEARCH_VARIANTS.register(_v.name, _v)

DEFAULT_VARIANT = "mcts+l+p"
