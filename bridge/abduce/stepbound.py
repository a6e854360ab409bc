"""The previous online step's optimum as a lower bound, asked as a
satisfiability question (issue 12, session 16: solving strategy ``step_bound``).

Why it is sound. Each online step grounds rules that define atoms of the new
visit only, so (splitting set theorem) every model of step t, restricted to
the atoms of the earlier steps, is a model of step t-1: the cost of the
earlier minimize literals is lexicographically at least step t-1's optimum
``prev``. The new step's own literals add at least ``low``, the sum of their
negative weights per level (a literal adds its weight or nothing). For
vectors, E >=lex prev and N >= low level by level give E + N >=lex prev +
low, so ``prev + low`` is a lower bound on every model of step t. More
assumptions (a settled past that grew) only remove models, so the bound
stays sound when the assumptions of step t-1 are among those of step t.

How it is used. clasp is first asked for models whose cost is at most the
bound (opt-mode ``enum,<bound>``, two models, :data:`BOUND_CONFLICTS`). A
model found has cost at most the bound and at least the bound, so it is
optimal, and "exhausted with one model" proves it the only optimal one: the
step needs no proof of optimality, which is what the core-guided search
spends its time on (docs/results/scale.md). Otherwise the step is optimised
as before, but stopped at the first model whose cost is the bound (the next
cost, the lowest level plus one, when the question was exhausted with no
model), and asked at that cost once more for the two optimal models. A
model whose cost or levels are not the bound's is never taken; with no
model the abducer's own solve (``solve_preferred``) answers. So the cost,
the uniqueness and the candidate count are those of the full solve; among
equally good maps the one reported may be another. Measured slower than
the full solve (clasp's search under a cost bound is slower than its
core-guided search here), so the abducer has it off
(docs/results/scale.md, "Issue 12, session 16").

Not used (the full solve instead) when the previous step was not solved to
a proven optimum, when an external was set since, when the step brings a
cost level the previous optimum did not have, or with P7's tie-break (its
uniqueness is judged on the levels above it).
"""
from __future__ import annotations

from dataclasses import dataclass, field
from typing import Sequence

import clingo

from bridge.abduce.topomap import Decoder, Result

#: Conflicts each bounded question may take before the step is solved in
#: full: a budget, deterministic (clasp's solve limit).
BOUND_CONFLICTS = 500


@dataclass
class StepBound:
    """The state :class:`~bridge.abduce.abducer.IncrementalAbducer` keeps for
    the strategy: the last proven optimum and the new steps' lowest costs.
    Register it as the Control's observer before grounding (it reads the
    weights of every ground minimize literal)."""

    on: bool = True                             # the strategy is used (False: every step solved in full)
    prev: dict[int, int] | None = None          # priority -> cost of the last proven optimum
    held: frozenset = frozenset()               # the assumptions it was proven under
    low: dict[int, int] = field(default_factory=dict)   # priority -> the new steps' least cost
    used: int = 0                               # steps answered at the bound by the first question
    stopped: int = 0                            # steps whose optimisation stopped at the bound

    def minimize(self, priority: int, literals: Sequence[tuple[int, int]]) -> None:
        """Observer hook: a ground minimize statement's literals and weights."""
        self.low[priority] = self.low.get(priority, 0) + sum(min(0, w) for _, w in literals)

    def invalidate(self) -> None:
        """Something other than a new step changed the program's models (an external)."""
        self.prev = None

    def note(self, result: Result, assumptions: Sequence[tuple[clingo.Symbol, bool]],
             tiebreak: int) -> None:
        """After a solve: keep its optimum when it is proven (a map, not stopped by a
        limit, no tie-break level), and start counting the next steps' literals."""
        proven = result.map is not None and not result.limited and tiebreak not in result.priority
        self.prev = dict(zip(result.priority, result.cost)) if proven else None
        self.held = frozenset(assumptions)
        self.low = {}

    def bound(self, assumptions: Sequence[tuple[clingo.Symbol, bool]]) -> tuple[tuple[int, ...], tuple[int, ...]] | None:
        """The lower bound on this step's cost (levels high to low, costs), or None."""
        if self.prev is None or not self.held <= frozenset(assumptions) or set(self.low) - set(self.prev):
            return None
        levels = tuple(sorted(self.prev, reverse=True))
        return levels, tuple(self.prev[p] + self.low.get(p, 0) for p in levels)


def _optimal(decoder: Decoder, found: list[list[clingo.Symbol]], cost: tuple[int, ...],
             priority: tuple[int, ...], choice: frozenset[str]) -> Result:
    """The Result of the optimal models ``found`` (their shown atoms; one or two) at ``cost``."""
    maps = [decoder.decode(shown) for shown in found]
    return Result(map=maps[0], unique=len(maps) == 1, optimal=maps, cost=cost, priority=priority,
                  chosen=frozenset(s for s in found[0] if s.name in choice))


def ask(ctl: clingo.Control, decoder: Decoder, levels: tuple[int, ...], bound: tuple[int, ...],
        assumptions: Sequence[tuple[clingo.Symbol, bool]], choice: frozenset[str],
        conflicts: int | None = BOUND_CONFLICTS) -> Result | bool | None:
    """Models of cost at most ``bound`` (at most two, within ``conflicts``; None:
    no budget): the optimal Result when one has exactly that cost, False when
    none exists (exhausted), None otherwise (budget spent, or a cost off the bound)."""
    conf = ctl.configuration.solve
    conf.opt_mode = "enum," + ",".join(str(c) for c in bound)
    conf.models = 2
    limit = conf.solve_limit
    if conflicts is not None:
        conf.solve_limit = str(conflicts)
    found: list[list[clingo.Symbol]] = []
    try:
        with ctl.solve(yield_=True, assumptions=list(assumptions)) as handle:
            for model in handle:
                if tuple(model.cost) != bound or tuple(model.priority) != levels:
                    return None
                found.append(model.symbols(shown=True))
            if len(found) < 2 and not handle.get().exhausted:
                return None
    finally:
        conf.solve_limit = limit
    if not found:
        return False
    return _optimal(decoder, found, bound, levels, choice)


def optimise_to(state: StepBound, ctl: clingo.Control, decoder: Decoder, levels: tuple[int, ...],
                bound: tuple[int, ...], assumptions: Sequence[tuple[clingo.Symbol, bool]],
                choice: frozenset[str]) -> Result | None:
    """The step's optimisation (opt-mode optN, the abducer's search), stopped at
    the first model whose cost is the lower bound ``bound``: that model is
    optimal without the proof, and :func:`ask` then finds the two optimal
    models (or proves one the only one). A search that finishes first gives its
    proven optimum as ``solve_preferred`` does (no tie-break level here)."""
    conf = ctl.configuration.solve
    conf.opt_mode, conf.models = "optN", 0
    optimal: list[list[clingo.Symbol]] = []
    cost: tuple[int, ...] = ()
    priority: tuple[int, ...] = ()
    stopped = False
    with ctl.solve(yield_=True, assumptions=list(assumptions)) as handle:
        for model in handle:
            if model.optimality_proven:
                optimal.append(model.symbols(shown=True))
                cost, priority = tuple(model.cost), tuple(model.priority)
                if len(optimal) >= 2:
                    break
            elif tuple(model.cost) == bound and tuple(model.priority) == levels:
                stopped = True
                break
    if stopped:        # a model at the lower bound: optimal
        state.stopped += 1
        found = ask(ctl, decoder, levels, bound, assumptions, choice, conflicts=None)
        return found if isinstance(found, Result) else None
    if not optimal:    # no map: the full solve says so
        return None
    return _optimal(decoder, optimal, cost, priority, choice)


def solve_bounded(state: StepBound, ctl: clingo.Control, decoder: Decoder,
                  assumptions: Sequence[tuple[clingo.Symbol, bool]], choice: frozenset[str]) -> Result | None:
    """The step's preferred result: first asked at the lower bound within
    :data:`BOUND_CONFLICTS`, then optimised and stopped at the bound (the next
    cost up when the first question proved the bound too low); None when
    there is no bound (the abducer's full solve answers)."""
    start = state.bound(assumptions) if state.on else None
    if start is None:
        return None
    levels, bound = start
    answer = ask(ctl, decoder, levels, bound, assumptions, choice)
    if isinstance(answer, Result):
        state.used += 1
        return answer
    if answer is False:
        bound = bound[:-1] + (bound[-1] + 1,)
    return optimise_to(state, ctl, decoder, levels, bound, assumptions, choice)
