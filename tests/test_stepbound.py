"""The online step bound (bridge.abduce.stepbound, issue 12 session 16): the
previous step's optimum plus the new step's least cost is a lower bound on
the step's cost, and the strategy that asks at it gives the same costs,
uniqueness and candidate counts as the full solve, on every example and on
small offices. It is off by default (slower on the offices measured,
docs/results/scale.md, "Issue 12, session 16"); the switch is
``IncrementalAbducer(step_bound=True)``.
"""
from __future__ import annotations

import clingo
import pytest
from asp_cases import CONSISTENT_LPM_EXAMPLES

from bridge.abduce import abducer as abducer_module
from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.program import ASP_DIR
from bridge.abduce.stepbound import StepBound
from bridge.facts.schema import Observations, parse_file
from bridge.synthetic.graphrun import simulate
from bridge.synthetic.gridoffice import office


def _office(size: int, seed: int) -> Observations:
    world, route = office(size, seed)
    return simulate(world, [route], seed=seed).obs


def _steps(obs: Observations, step_bound: bool, **consts: int) -> tuple[list[tuple], IncrementalAbducer]:
    """Every online step: cost, uniqueness, count, the map's places when unique;
    and, with the bound on, that each step's bound was at most its optimum."""
    abducer = IncrementalAbducer(consts, step_bound=step_bound)
    steps = []
    for v in obs.visits():
        abducer.add_visit(obs.for_visit(v), solve=False)
        bound = abducer._bound.bound(abducer.assumptions) if step_bound else None
        result = abducer.preferred()
        if result.map is None:
            steps.append((v, None))
            break
        if bound is not None:
            levels, low = bound
            assert levels == result.priority and low <= result.cost, (v, low, result.cost)
        place_of = tuple(sorted(result.map.place_of.items())) if result.unique else None
        steps.append((v, result.cost, result.unique, abducer.count(1000), place_of))
    return steps, abducer


def test_the_default_is_off() -> None:
    assert abducer_module.STEP_BOUND is False
    assert IncrementalAbducer()._bound.on is False


@pytest.mark.parametrize("name", CONSISTENT_LPM_EXAMPLES)
def test_examples_online_are_the_same_with_the_bound(name: str) -> None:
    obs = parse_file(str(ASP_DIR / "examples" / f"{name}.lp"))
    assert _steps(obs, True)[0] == _steps(obs, False)[0]


@pytest.mark.parametrize("seed", [1, 2])
def test_small_offices_online_are_the_same_with_the_bound(seed: int) -> None:
    obs = _office(5, seed)
    with_, abducer = _steps(obs, True)
    assert with_ == _steps(obs, False)[0]
    # it bites: some steps are answered at the bound, without the proof
    assert abducer._bound.used + abducer._bound.stopped > 0


def test_a_small_office_with_a7_off_is_the_same_with_the_bound() -> None:
    obs = _office(4, 3)
    assert _steps(obs, True, a7=0)[0] == _steps(obs, False, a7=0)[0]


def test_the_bound_is_the_previous_optimum_plus_the_least_step_cost() -> None:
    state = StepBound()
    state.prev, state.low = {2: 10, 1: 7}, {2: 0, 1: -1}
    assert state.bound([]) == ((2, 1), (10, 6))
    state.low = {3: 0}     # a level the previous optimum did not have: no bound
    assert state.bound([]) is None


def test_an_external_or_fewer_assumptions_drop_the_bound() -> None:
    a = clingo.Function("a")
    state = StepBound(prev={2: 1}, held=frozenset({(a, True)}))
    assert state.bound([]) is None                     # an assumption released
    assert state.bound([(a, True)]) == ((2,), (1,))
    state.invalidate()
    assert state.bound([(a, True)]) is None
