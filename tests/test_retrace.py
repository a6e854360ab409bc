"""Two ground-size devices of asp/causal.lp must not change the answers:

- retraced visits (``retrace=1``): a visit the robot reaches by going back
  the way it came is placed by A2 and A3 before the choice, and names no
  place;
- A2 by node bits (single-shot, at places at least ``a2_bits_from``
  visits may be at; ``a2_bits_from=0``: at every place): every observation
  from a node agrees with the others on every bit of the arrival node,
  instead of pairs of observations (``a2_pairs=1``, the online abducer);
  there the new segments are counted by the first observation from each
  node.

Both variants of each must admit exactly the same candidate maps and the
same preferred cost, on every example with the switches that matter, on
small offices (lengths and headings off: many candidates) and on a corridor
driven back and forth. That both bite: the corridor grounds a constant
number of place atoms per visit with retrace on, and a growing number
without it.
"""
from __future__ import annotations

from pathlib import Path

import pytest
from asp_cases import candidate_maps, switch_consts

from bridge.abduce.abducer import solve
from bridge.abduce.program import SHOW, load_program, make_control
from bridge.facts.schema import parse_text
from bridge.synthetic.graphrun import simulate
from bridge.synthetic.graphworld import GraphWorld, Place, corridor
from bridge.synthetic.gridoffice import office

EXAMPLES = Path(__file__).resolve().parent.parent / "asp" / "examples"
LPM_EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")
#: Pairs everywhere, node bits everywhere, the defaults (bits at busy places
#: only), each with and without retraced visits.
VARIANTS = ({"retrace": 0, "a2_pairs": 1}, {"retrace": 1, "a2_pairs": 1},
            {"retrace": 0, "a2_bits_from": 0}, {"retrace": 1, "a2_bits_from": 0},
            {"retrace": 0}, {})


def _keys(facts: str, **consts: int) -> set[tuple]:
    return {tuple(sorted(m.items())) for m in candidate_maps(facts, **consts)}


def _same(facts: str, **consts: int) -> set[tuple]:
    """The candidate maps, the same under every variant, and the same
    preferred cost (fewest places, then paths counted by new segments)."""
    maps = [_keys(facts, **variant, **consts) for variant in VARIANTS]
    assert all(m == maps[0] for m in maps[1:])
    obs = parse_text(facts)
    costs = {tuple(solve(obs, consts={**variant, **consts}).cost) for variant in VARIANTS}
    assert len(costs) == 1
    return maps[0]


def _corridor_facts(travels: int) -> str:
    places = (Place(0.0, 0.0), Place(12.0, 0.0))
    world = GraphWorld(places, (corridor(places, 0, 1),), name="corridor")
    return simulate(world, [[v % 2 for v in range(travels + 1)]], seed=0).obs.to_text()


@pytest.mark.parametrize("name", LPM_EXAMPLES)
@pytest.mark.parametrize("switch", ["", "a7=0", "a6=0", "a5=0", "a4=0"], ids=lambda s: s or "default")
def test_every_variant_admits_the_same_maps(name: str, switch: str) -> None:
    consts = switch_consts(switch)
    maps = _same((EXAMPLES / f"{name}.lp").read_text(encoding="utf-8"), **consts)
    assert bool(maps) == (name != "inconsistent")


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_every_variant_admits_the_same_maps_of_small_offices(seed: int) -> None:
    world, route = office(4, seed)
    facts = simulate(world, [route], seed=seed).obs.to_text()
    assert len(_same(facts, a6=0, a7=0)) > 1


def test_a_corridor_has_one_map_in_every_variant() -> None:
    # A2 and A3 leave one map, two places visited in turn, whatever else is on.
    facts = _corridor_facts(30)
    for switch in ({}, {"a7": 0, "a6": 0, "a5": 0}):
        (only,) = _same(facts, **switch)
        assert {place for _, (place, _) in only} == {0, 1}
        assert all(place == v % 2 for v, (place, _) in only)


def test_a_retrace_that_contradicts_a_star_leaves_no_map() -> None:
    # A dead end, a corridor place, back to the dead end... but the visit
    # reached by going back has a crossing's star: A2 and A3 put it at the
    # dead end's place, which A1 forbids, with or without the retrace rule.
    facts = ("dstate(0,0,midline). dstate(0,1,deadend). reverse(0,0,1). reverse(0,1,0).\n"
             "dstate(1,0,midline). dstate(1,1,midline). reverse(1,0,1). reverse(1,1,0).\n"
             "travel(0,0,0).\n"
             "dstate(2,0,midline). dstate(2,1,midline). dstate(2,2,midline). dstate(2,3,midline).\n"
             "reverse(2,0,2). reverse(2,2,0). reverse(2,1,3). reverse(2,3,1).\n"
             "travel(1,1,0).\n")
    for variant in VARIANTS:
        assert not candidate_maps(facts, **variant)
    assert candidate_maps(facts, a2=0)


def _place_atoms(facts: str, **consts: int) -> int:
    ctl = make_control(consts)
    load_program(ctl, online=False, extra=SHOW)
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    return sum(1 for a in ctl.symbolic_atoms.by_signature("at_place", 3))


def test_retrace_keeps_the_corridor_choice_constant() -> None:
    short, long = _corridor_facts(20), _corridor_facts(80)
    assert _place_atoms(long) <= 2 * 81          # at most two places for every visit
    assert _place_atoms(long, retrace=0) > 10 * _place_atoms(short, retrace=0)
