"""A2 own travels (asp/local.lp, ``a2_own``) must not change the answers.

Before the choice, a rotation of visit T at the place named by P is no
``may_be`` when A2 and A3 against P's own travels rule it out: T would
arrive on the node P itself arrived on (or leave the node P left by), so
T's source would have to share a place, at the right node, with P's source
(or P's successor), and no rotation A1 leaves them has it; or (A6) the two
travels, then on one segment, differ in length. ``-c a2_own=0`` is the
encoding before. Both must admit the same candidate maps and preferred
costs, single-shot (the default encoding and the online one) and online
step by step, with the axiom switches the rule depends on, on the command
line and in the library. That the rule bites: fewer ``may_be`` atoms on a
small office, on both paths.
"""
from __future__ import annotations

import pytest
from asp_cases import CONSISTENT_LPM_EXAMPLES, online_steps, same_maps_either_way, shown_may_be

from bridge.abduce.program import ASP_DIR, SHOW, load_program, make_control
from bridge.facts.schema import Observations
from bridge.synthetic.graphrun import simulate
from bridge.synthetic.gridoffice import office

EXAMPLES = (*CONSISTENT_LPM_EXAMPLES, "inconsistent")
#: The switches the rule depends on (A1 off: no rule; A6: its length test).
SWITCHES = ({}, {"a5": 0}, {"a6": 0}, {"a7": 0})


def _example(name: str) -> str:
    return (ASP_DIR / "examples" / f"{name}.lp").read_text(encoding="utf-8")


def _office(size: int, seed: int) -> Observations:
    world, route = office(size, seed)
    return simulate(world, [route], seed=seed).obs


def _same_single_shot(facts: str, **consts: int) -> int:
    """With and without the rule (``a2_own``): the same candidate maps and
    preferred cost, in both encodings; the number of candidate maps."""
    return same_maps_either_way(facts, "a2_own", **consts)


@pytest.mark.parametrize("name", EXAMPLES)
@pytest.mark.parametrize("switch", SWITCHES, ids=lambda s: ",".join(f"{k}={v}" for k, v in s.items()) or "default")
def test_the_rule_admits_the_same_maps(name: str, switch: dict[str, int]) -> None:
    assert (_same_single_shot(_example(name), **switch) > 0) == (name != "inconsistent")


@pytest.mark.slow
@pytest.mark.parametrize("seed", [0, 1])
def test_the_rule_admits_the_same_maps_of_small_offices(seed: int) -> None:
    # A6 and A7 off: many candidate maps, so many rotations to rule out.
    assert _same_single_shot(_office(4, seed).to_text(), a6=0, a7=0) > 1


def _atoms(obs: Observations, name: str, **consts: int) -> int:
    ctl = make_control(consts)
    load_program(ctl, online=False, extra=SHOW)
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    return sum(1 for _ in ctl.symbolic_atoms.by_signature(name, 3))


def test_the_rule_bites_in_the_library() -> None:
    obs = _office(4, 2)
    assert _atoms(obs, "may_be") < 0.8 * _atoms(obs, "may_be", a2_own=0)
    assert _atoms(obs, "a2_own", a1=0) == 0 < _atoms(obs, "a2_own")   # A1 off: no rule


def test_the_rule_bites_on_the_command_line(tmp_path) -> None:
    facts, show = tmp_path / "office.lp", tmp_path / "show.lp"
    facts.write_text(_office(4, 2).to_text())
    show.write_text("#show may_be/3.\n")
    on, cost_on = shown_may_be(str(facts), str(show))
    off, cost_off = shown_may_be(str(facts), str(show), "-c", "a2_own=0")
    assert 0 < on < 0.8 * off
    assert cost_on == cost_off != ""


def _online(obs: Observations, **consts: int) -> list[tuple]:
    """Every online step (:func:`asp_cases.online_steps`)."""
    return online_steps(obs, **consts)


def test_online_steps_of_an_office_are_unchanged_by_the_rule() -> None:
    obs = _office(4, 2)
    with_ = _online(obs)
    assert with_ == _online(obs, a2_own=0)
    assert with_[-1][1] is not None
