"""Solving with clasp's threads in a portfolio (issue 12, session 9):
``solve(..., threads=2)`` runs model-guided and core-guided optimisation in
parallel (``bridge.abduce.program.PORTFOLIO``). It must give the answers one
thread gives: the same optimal cost, the same uniqueness, the same number of
candidate maps, and, where the optimum is unique, the same preferred map
(among equally good maps which one comes first is left to the threads'
timing)."""
from __future__ import annotations

import pytest
from asp_cases import assert_same_answers, switch_consts

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.program import ASP_DIR, make_control
from bridge.facts.schema import parse_file

EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")


@pytest.mark.parametrize("switch", ["", "a5=0", "a7=0"])
@pytest.mark.parametrize("name", EXAMPLES)
def test_two_threads_agree_with_one(name: str, switch: str) -> None:
    obs = parse_file(str(ASP_DIR / "examples" / f"{name}.lp"))
    consts = switch_consts(switch)
    assert_same_answers(solve(obs, count=True, consts=consts, cap=300, threads=2),
                        solve(obs, count=True, consts=consts, cap=300))


def test_thread_count_below_one_is_an_error() -> None:
    with pytest.raises(ValueError, match="threads"):
        make_control(None, threads=0)


def test_online_two_threads_agree_step_by_step() -> None:
    """The online abducer with two threads: every step's cost and uniqueness
    as with one (ACES route, 15 steps)."""
    obs = parse_file(str(ASP_DIR / "examples" / "aces_route.lp"))
    one, two = IncrementalAbducer(), IncrementalAbducer(threads=2)
    for v in obs.visits():
        a, b = one.add_visit(obs.for_visit(v)), two.add_visit(obs.for_visit(v))
        assert (b.cost, b.unique) == (a.cost, a.unique), v
