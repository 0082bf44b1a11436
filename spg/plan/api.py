"""Plan search entry point: a demonstration and a concept library -> the top-k grounded plans."""

from __future__ import annotations

import time
from dataclasses import dataclass, replace
from typing import Callable, Mapping, Sequence

from spg.core.movers import HeadMover, PrimitivePolicy
from spg.core.types import MakeConcept, Plan
from spg.ground.demonstration import Demonstration
from spg.lang import ConceptDef
from spg.plan.abstract_model import AbstractModel, ModelLimits
from spg.plan.instruction import sketch_instruction
from spg.plan.macros import MacroTable
from spg.plan.mcts import MCTS, SearchConfig
from spg.plan.part_registry import POLICIES, PartsContext
from spg.plan.plans import top_plans
from spg.plan.targets import DemoTargets
from spg.world.config import WorldConfig

Sketcher = Callable[[str, Sequence[str]], "tuple[str, int] | None"]
_SEARCH = SearchConfig()  # the search defaults, stated once (in SearchConfig)
DEFAULT_POLICY = "oracle-stand-in"  # pi when none is given: the analytic stand-in (spg.plan.part_registry)


@dataclass(frozen=True)
class PlanConfig:
    """How to search: variant, budget, k, discount, UCB constant, seed, pluggable head mover/policy.

    The search fields (variant … head_stack) mean what they mean in `SearchConfig` and default to
    its defaults (head_stack False: store/reset_head are offered in a second search, only when
    the first cannot explain the demonstration). `k`: plans kept. `head_mover` / `policy`: None
    for the analytic move_head and the analytic pi stand-in, made for each demonstration's block edge.
    `check_instruction`: when the instruction names a concept already in the library, the
    demonstration is explained by that concept's call (and flagged if the call does not
    reproduce it) instead of being searched.
    """

    variant: str = _SEARCH.variant
    expansions: int = _SEARCH.expansions
    k: int = 5
    gamma: float = _SEARCH.gamma
    ucb_c: float = _SEARCH.ucb_c
    seed: int = _SEARCH.seed
    extra_expansions: int = _SEARCH.extra_expansions
    max_idle: int | None = _SEARCH.max_idle
    head_stack: bool = _SEARCH.head_stack
    head_mover: HeadMover | None = None
    policy: PrimitivePolicy | None = None
    world: WorldConfig = WorldConfig()
    limits: ModelLimits = ModelLimits()
    check_instruction: bool = True
    sketch: Sketcher | None = None

    def search(self) -> SearchConfig:
        """The MCTS part of this configuration (every SearchConfig field, by name)."""
        return SearchConfig(
            variant=self.variant,
            expansions=self.expansions,
            gamma=self.gamma,
            ucb_c=self.ucb_c,
            seed=self.seed,
            extra_expansions=self.extra_expansions,
            max_idle=self.max_idle,
            head_stack=self.head_stack,
        )


@dataclass(frozen=True)
class PlanResult:
    """Plans (best first), effort, and a one-line verdict on how well the best plan explains the demo.

    `expansions` counts tree nodes created (the budget unit); `transitions` counts actions the
    abstract model evaluated (every macro tried at every expanded node, valid or not).
    """

    plans: tuple[Plan, ...]
    expansions: int
    wall_time: float
    verdict: str
    explained: bool
    variant: str
    transitions: int = 0

    @property
    def best(self) -> Plan | None:
        """The best plan, if any."""
        return self.plans[0] if self.plans else None

    @property
    def suspect(self) -> bool:
        """True when the demonstration may not match its instruction (not fully explained)."""
        return not self.explained


def _verdict(plan: Plan | None, n: int, as_call: str = "") -> tuple[str, bool]:
    """Human verdict and whether every placement is explained."""
    if n == 0:
        return "the demonstration places no blocks", False
    m = plan.placements_matched if plan is not None else 0
    via = f" as {as_call}" if as_call else ""
    if m >= n:
        return f"explains all {n} placements{via}", True
    return f"explains {m} of {n} placements{via} — the demonstration may not match its instruction", False


def _instruction_plan(model: AbstractModel, table: MacroTable, name: str, size: int) -> Plan:
    """Score the instruction's own call name(size) against the demonstration (extra blocks count 0)."""
    n = model.n_expected
    offs = table.offsets(name, size, 10 * n + 100) or ()
    sims = [model.similarity(c, i) for i, c in enumerate(offs[:n])]
    matched = sum(1 for s in sims if s >= model.limits.match_threshold)
    if len(offs) > n:  # the call builds more than was demonstrated: not an explanation
        matched = min(matched, n - 1)
    return Plan((MakeConcept(name, size),), float(sum(sims)), matched, n)


def plan_demonstration(
    demo: Demonstration,
    concepts: Mapping[str, ConceptDef],
    config: PlanConfig = PlanConfig(),
    macros: MacroTable | None = None,
) -> PlanResult:
    """Search the top-k plans that explain `demo` with the library `concepts`.

    `macros` is an optional footprint cache to share across calls (it is rebuilt if it was made
    for other concepts). Concepts with several size parameters are macros over all their sizes.
    """
    t0 = time.perf_counter()
    search = config.search()
    targets = DemoTargets.from_demo(demo)
    table = (
        macros
        if macros is not None and macros.serves(concepts, demo.edge)
        else MacroTable(concepts, demo.edge)
    )
    variant = search.search_variant
    uses_library = variant.macros
    model = AbstractModel(
        targets, table if uses_library else None, config.world, config.head_mover, config.limits
    )
    if config.check_instruction and targets.n_expected:
        single = tuple(n for n in table.names if table.arity(n) == 1)
        sk = (config.sketch or sketch_instruction)(demo.instruction, single)
        if sk is not None and sk[0] in concepts:
            plan = _instruction_plan(model, table, *sk)
            verdict, ok = _verdict(plan, model.n_expected, f"{sk[0]}({sk[1]})")
            return PlanResult((plan,), 0, time.perf_counter() - t0, verdict, ok, config.variant)
    if not targets.n_expected:
        verdict, ok = _verdict(None, 0)
        return PlanResult((), 0, time.perf_counter() - t0, verdict, ok, config.variant)
    policy = config.policy or POLICIES.get(DEFAULT_POLICY)(
        PartsContext(world=replace(config.world, edge=demo.edge))
    )
    result = MCTS(model, policy, search).run()
    k = config.k if variant.tree else 1
    plans = top_plans(model, result.leaves, k)
    expansions, transitions = result.expansions, result.transitions
    explained = plans and plans[0].placements_matched >= model.n_expected
    if variant.pruned and variant.tree and not search.head_stack and not explained:
        # The pruned primitives cannot come back down: search again offering store/reset_head.
        again = MCTS(model, policy, replace(search, head_stack=True)).run()
        expansions, transitions = expansions + again.expansions, transitions + again.transitions
        more = top_plans(model, again.leaves, k)
        if more and (
            not plans
            or (more[0].placements_matched, more[0].reward) > (plans[0].placements_matched, plans[0].reward)
        ):
            plans = more
    verdict, ok = _verdict(plans[0] if plans else None, model.n_expected)
    return PlanResult(plans, expansions, time.perf_counter() - t0, verdict, ok, config.variant, transitions)
