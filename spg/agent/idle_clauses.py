"""Clauses around a request that carry nothing to read ("my little one wants ...", "..., if you
have them", "... for the model", "... that is already there").

A run of words the reader did not read is ignored (and said so in `understood`) only when
- every word of it is an idle word below: a closed list of words the reader knows to say nothing
  about what to build (pronouns, determiners, auxiliaries, a few everyday verbs and nouns). A word
  the reader does not know ("frobnicate", "zorbly", a misspelt colour) is never idle, so an
  unknown word is still refused, with its suggestion;
- it stands at an edge: at the start or the end of the instruction, or next to a sentence or
  clause mark (. ; ! ? , :). A run inside the request ("a tower the of size 3") is no clause.
"""

from __future__ import annotations

from typing import Callable

IDLE_WORDS = frozenset(
    """
    i me my mine we us our ours you your yours he him his she her hers they them their theirs it its
    this that these those there here someone somebody everyone anybody one ones
    is are was were be been being am has have had having do does did done got get gets getting
    will would shall should can could may might must
    if when whenever as for to on at from of about into onto
    the a an some already still yet too also really very
    want wants wanted wanting need needs needed like likes liked love loves wish wishes hope hopes
    ask asks asked asking says said say think thinks thought
    kid kids son daughter child children boy girl friend friends boss teacher mum mom dad family
    little small model table desk class school project game party demo display room office
    today tomorrow tonight later soon now afterwards thing
    hi hello hey dear robot please thanks thank cheers ok okay sure great
    possible available handy spare lying enough
    """.split()
)
# marks a clause or sentence ends at
_EDGES = frozenset(". ; ! ? , :".split())


def idle_clause(
    toks: list[str], run: tuple[int, int], loose: Callable[[int], bool]
) -> tuple[int, int] | None:
    """The clause (start, end) the unread words toks[run] stand in, when it carries nothing to
    read; else None. `loose(i)`: whether toks[i] was skipped as a filler or adjective (no part
    read there); the clause may reach its edge across such words ("my little one | wants")."""
    a, b = run
    words = toks[a:b]
    if not words or not all(t in IDLE_WORDS or t in _EDGES for t in words):
        return None
    if not any(t not in _EDGES for t in words):
        return run
    lo, hi = a, b
    while lo > 0 and toks[lo - 1] not in _EDGES and loose(lo - 1):
        lo -= 1
    while hi < len(toks) and toks[hi] not in _EDGES and loose(hi):
        hi += 1
    starts = lo == 0 or toks[lo - 1] in _EDGES  # "my little one wants ..."
    ends = hi == len(toks) or toks[hi] in _EDGES  # "... for the demo today"
    if not (starts or ends):
        return None
    return (lo if starts else a), (hi if ends else b)


def idle_run(toks: list[str], run: tuple[int, int], loose: Callable[[int], bool]) -> bool:
    """Whether the unread words toks[run] are a clause that carries nothing to read."""
    return idle_clause(toks, run, loose) is not None
