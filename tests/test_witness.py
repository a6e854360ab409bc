"""A2 witnesses (asp/causal.lp, ``a2_witness``) must not change the answers.

An observation of a retraced visit runs from and to the nodes of the
earlier observation its retrace follows, in every candidate map; with
witnesses on it is checked against that one alone, left out of every
``same_src`` pair, and a step whose observations are both witnessed walks
no A5 walk. ``-c a2_witness=0`` is the encoding before: pairs between every
two observations from a node. Both must admit the same candidate maps and
preferred costs, single-shot (the default encoding and the online one,
``a2_pairs=1 a5_walk=1``) and online step by step, with the axiom switches
that change what witnesses there are (A1 off: the implied observation has
none) or what they are used for (A5, A6). That witnesses bite: the
corridor's online steps ground no pair, and A6 still separates a retraced
travel whose length clashes.
"""
from __future__ import annotations

from pathlib import Path

import pytest
from asp_cases import candidate_maps, online_steps, same_maps_either_way

from bridge.abduce.abducer import IncrementalAbducer
from bridge.facts.schema import Observations, parse_text
from bridge.synthetic.graphrun import simulate
from bridge.synthetic.graphworld import GraphWorld, Place, corridor
from bridge.synthetic.gridoffice import office

EXAMPLES = Path(__file__).resolve().parent.parent / "asp" / "examples"
LPM_EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")
SWITCHES = ({}, {"a1": 0}, {"a5": 0}, {"a6": 0})


def _example(name: str) -> str:
    return (EXAMPLES / f"{name}.lp").read_text(encoding="utf-8")


def _corridor(travels: int) -> Observations:
    places = (Place(0.0, 0.0), Place(12.0, 0.0))
    world = GraphWorld(places, (corridor(places, 0, 1),), name="corridor")
    return simulate(world, [[v % 2 for v in range(travels + 1)]], seed=0).obs


def _same_single_shot(facts: str, **consts: int) -> int:
    """With and without the rule (``a2_witness``): the same candidate maps and
    preferred cost, in both encodings; the number of candidate maps."""
    return same_maps_either_way(facts, "a2_witness", **consts)


@pytest.mark.parametrize("name", LPM_EXAMPLES)
@pytest.mark.parametrize("switch", SWITCHES, ids=lambda s: ",".join(f"{k}={v}" for k, v in s.items()) or "default")
def test_witnesses_admit_the_same_maps(name: str, switch: dict[str, int]) -> None:
    assert (_same_single_shot(_example(name), **switch) > 0) == (name != "inconsistent")


@pytest.mark.parametrize("seed", [0, 1])
def test_witnesses_admit_the_same_maps_of_small_offices(seed: int) -> None:
    world, route = office(4, seed)
    facts = simulate(world, [route], seed=seed).obs.to_text()
    assert _same_single_shot(facts, a6=0, a7=0) > 1


def _online(obs: Observations, **consts: int) -> list[tuple]:
    """Every online step (:func:`asp_cases.online_steps`)."""
    return online_steps(obs, **consts)


@pytest.mark.parametrize("name", LPM_EXAMPLES)
def test_online_steps_are_unchanged_by_witnesses(name: str) -> None:
    obs = parse_text(_example(name))
    for switch in ({}, {"a1": 0}):
        with_, without = _online(obs, **switch), _online(obs, a2_witness=0, **switch)
        assert with_ == without
        assert len(with_) > 1


def test_online_steps_of_an_office_are_unchanged_by_witnesses() -> None:
    world, route = office(4, 2)
    obs = simulate(world, [route], seed=2).obs
    with_ = _online(obs)
    assert with_ == _online(obs, a2_witness=0)
    assert with_[-1][1] is not None


def _pairs_and_walks(obs: Observations, **consts: int) -> tuple[int, int]:
    abducer = IncrementalAbducer(consts)
    for v in obs.visits():
        abducer.add_visit(obs.for_visit(v), solve=False)
    atoms = abducer.control.symbolic_atoms
    return (sum(1 for _ in atoms.by_signature("same_src", 4)),
            sum(1 for _ in atoms.by_signature("walk", 4)))


def test_the_online_corridor_grounds_no_pairs_with_witnesses() -> None:
    obs = _corridor(40)
    pairs, walks = _pairs_and_walks(obs)
    assert pairs <= 4 and walks <= 8           # the first visits only, not one per visit
    old_pairs, old_walks = _pairs_and_walks(obs, a2_witness=0)
    assert old_pairs > 40 * 20 and old_walks >= 40


def test_a6_separates_a_retraced_travel_whose_length_clashes() -> None:
    # The corridor is 12 m; one travel of a retraced visit reads 40 m. A2 and
    # A3 put that visit at a known place, so A6 leaves no map (the travel
    # would share the corridor's one segment), with or without witnesses.
    obs = _corridor(6)
    (length,) = [x for x in obs.lengths if x.visit == 4]
    facts = obs.to_text().replace(f"travel_length(4,{length.cm}).", "travel_length(4,4000).")
    assert "travel_length(4,4000)." in facts
    for w in (0, 1):
        assert not candidate_maps(facts, a2_witness=w)
        assert candidate_maps(facts, a2_witness=w, a6=0)
