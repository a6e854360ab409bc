"""A2 next travels (asp/local.lp, ``a2_next``) must not change the answers.

Before the choice, a rotation R of visit T at the place named by P is no
``may_be`` when A2 and A3 against the travels that come after T rule it
out: T would leave the node that P (or a visit P's departure reached) left
by, or the node of P's implied observation, so T's successor would have to
share a node with that travel's arrival, and no rotation A1, A7 and A5
leave them has it; or (A6) the two travels, then on one segment, differ in
length; or a2_own's test with P's successor after T. ``-c a2_next=0`` is
the encoding before (session 14's). Both must admit the same candidate
maps and preferred costs in both single-shot encodings, with the switches
the rule depends on, on the command line and in the library; online the
rule grounds nothing (a step grounds before its successors exist), so the
online steps are unchanged. That the rule bites: fewer ``may_be`` atoms on
a small office, on both paths.
"""
from __future__ import annotations

import pytest
from asp_cases import CONSISTENT_LPM_EXAMPLES, online_steps, same_maps_either_way, shown_may_be

from bridge.abduce.program import ASP_DIR, SHOW, load_program, make_control
from bridge.facts.schema import Observations
from bridge.synthetic.graphrun import simulate
from bridge.synthetic.gridoffice import office

EXAMPLES = (*CONSISTENT_LPM_EXAMPLES, "inconsistent")
#: The switches the rule depends on (A6: its length test; A5, A7: a1_may);
#: A5 and A7 off are ``slow`` (make test's budget). With ``a2_own`` off the
#: rule grounds nothing (``a2_next_on``), so that switch needs no case.
SWITCHES = ({}, {"a6": 0}, pytest.param({"a5": 0}, marks=pytest.mark.slow),
            pytest.param({"a7": 0}, marks=pytest.mark.slow))


def _ids(switch) -> str:
    return ",".join(f"{k}={v}" for k, v in switch.items()) or "default"


def _example(name: str) -> str:
    return (ASP_DIR / "examples" / f"{name}.lp").read_text(encoding="utf-8")


def _office(size: int, seed: int) -> Observations:
    world, route = office(size, seed)
    return simulate(world, [route], seed=seed).obs


@pytest.mark.parametrize("name", EXAMPLES)
@pytest.mark.parametrize("switch", SWITCHES, ids=_ids)
def test_the_rule_admits_the_same_maps(name: str, switch: dict[str, int]) -> None:
    count = same_maps_either_way(_example(name), "a2_next", **switch)
    assert (count > 0) == (name != "inconsistent")


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1, 2])
def test_the_rule_admits_the_same_maps_of_small_offices(seed: int) -> None:
    # A6 and A7 off: many candidate maps, so many rotations to rule out.
    assert same_maps_either_way(_office(4, seed).to_text(), "a2_next", a6=0, a7=0) > 1


def test_the_rule_admits_the_same_maps_of_an_office_with_lengths() -> None:
    # A6 on, A7 off: the length test of the rule is used.
    assert same_maps_either_way(_office(4, 2).to_text(), "a2_next", a7=0) >= 1


def _atoms(obs: Observations, name: str, arity: int = 3, **consts: int) -> int:
    ctl = make_control(consts)
    load_program(ctl, online=False, extra=SHOW)
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    return sum(1 for _ in ctl.symbolic_atoms.by_signature(name, arity))


def test_the_rule_bites_in_the_library() -> None:
    obs = _office(5, 2)
    assert _atoms(obs, "may_be") < 0.9 * _atoms(obs, "may_be", a2_next=0)
    assert _atoms(obs, "a2_next", 4, a1=0) == 0 < _atoms(obs, "a2_next", 4)   # A1 off: no rule
    assert _atoms(obs, "a2_next", 4, a2_next=0) == 0 == _atoms(obs, "a2_next", 4, a2_own=0)


def test_the_rule_bites_on_the_command_line(tmp_path) -> None:
    facts, show = tmp_path / "office.lp", tmp_path / "show.lp"
    facts.write_text(_office(5, 2).to_text())
    show.write_text("#show may_be/3.\n")
    on, cost_on = shown_may_be(str(facts), str(show))
    off, cost_off = shown_may_be(str(facts), str(show), "-c", "a2_next=0")
    assert 0 < on < 0.9 * off
    assert cost_on == cost_off != ""


def test_online_steps_of_an_office_are_unchanged_by_the_rule() -> None:
    obs = _office(4, 2)
    with_ = online_steps(obs)
    assert with_ == online_steps(obs, a2_next=0)
    assert with_[-1][1] is not None
