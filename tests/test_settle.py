"""The settled past of the online abducer (bridge.abduce.settle, issue 11 session 9).

A visit older than the window whose choices stayed the same for ``stable``
steps is held by assumptions; a step with no map under them releases them.
"""
from __future__ import annotations

import clingo

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.online import abduce_online, add_visit_online
from bridge.abduce.program import ASP_DIR
from bridge.abduce.settle import Settle, hold_around, settled_prefix
from bridge.facts.schema import parse_file

ACES = ASP_DIR / "examples" / "aces_route.lp"


def _online(obs, consts, settle):
    abducer = IncrementalAbducer(consts)
    results = []
    for v in obs.visits():
        result, _, split = add_visit_online(abducer, obs.for_visit(v), count=False, cap=1, out=None,
                                            settle=settle)
        assert not split
        results.append((result, list(abducer.assumptions)))
    return abducer, results


def test_prefix_needs_age_and_stability():
    settle = Settle(window=2, stable=2)
    visits = [0, 1, 2, 3, 4]
    settle.seen = {0: (frozenset(), 2), 1: (frozenset(), 1), 2: (frozenset(), 5)}
    assert settled_prefix(settle, visits) == 0          # 1 not stable long enough: the prefix stops
    settle.seen[1] = (frozenset(), 2)
    assert settled_prefix(settle, visits) == 2          # 3, 4 are inside the window
    assert settled_prefix(settle, visits[:2]) == -1     # nothing older than the window


def test_settled_visits_keep_their_choices_and_the_map():
    """ACES (misperception on): settling from a window of 2 holds the old
    visits' choices as in the map before, and ends at the single-shot
    optimum (no revision of the past is needed on this route)."""
    obs = parse_file(str(ACES))
    consts = {"misperception": 1}
    settle = Settle(window=2, stable=1)
    _, results = _online(obs, consts, settle)
    held = [lits for _, lits in results if lits]
    assert held, "nothing was ever settled"
    for (before, _), (after, lits) in zip(results, results[1:]):
        for atom, value in lits:
            if value:
                assert atom in after.chosen      # a held choice is in the next map
        assert all(atom in before.chosen for atom, value in lits if value)
    final = results[-1][0]
    single = solve(obs, consts=consts)
    assert final.map.place_of == single.map.place_of and final.cost == single.cost
    assert settle.releases == []


def test_choices_are_shown_atoms_of_every_visit():
    obs = parse_file(str(ACES))
    result = solve(obs, consts={"misperception": 1})
    visits_chosen = {s.arguments[0].number for s in result.chosen if s.name == "at_place"}
    assert visits_chosen == set(obs.visits())


def test_no_map_under_the_settled_past_releases_it():
    """A settled choice no map allows (every choice atom of visit 0 false)
    leaves no map: the step releases the past and finds the map the
    unsettled driver finds."""
    obs = parse_file(str(ACES))
    consts = {"misperception": 1}
    settle = Settle(window=2, stable=1)
    abducer = IncrementalAbducer(consts)
    visits = obs.visits()
    for v in visits[:-1]:
        add_visit_online(abducer, obs.for_visit(v), count=False, cap=1, out=None, settle=settle)
    settle.seen[0] = (frozenset({clingo.Function("at_place", [clingo.Number(0)] * 2 + [clingo.Number(1)])}), 9)
    result, _, _ = add_visit_online(abducer, obs.for_visit(visits[-1]), count=False, cap=1, out=None,
                                    settle=settle)
    assert settle.releases and set(settle.releases) == {visits[-1]}
    assert result.map is not None
    assert result.map.place_of == solve(obs, consts=consts).map.place_of


def test_off_by_default_and_unchanged():
    """abduce_online without settle holds nothing: the same maps as before."""
    obs = parse_file(str(ACES))
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None,
                        consts={"misperception": 1})
    run2 = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None,
                         consts={"misperception": 1}, settle=Settle(window=2, stable=1))
    assert run.result.map.place_of == run2.result.map.place_of
    assert run.result.unique and run2.result.unique


def test_the_end_sweep_holds_only_the_settled_prefix_unless_told_all():
    obs = parse_file(str(ACES))
    abducer, results = _online(obs, {"misperception": 1}, Settle(window=3, stable=1))
    result = results[-1][0]
    visits = abducer.visits
    held = lambda: {atom.arguments[0].number for atom, _ in abducer.assumptions}  # noqa: E731
    hold_around(abducer, result, visits[-1], 1)                       # session 9: every visit beyond the window
    assert held() == {v for v in visits if v < visits[-1] - 1}
    hold_around(abducer, result, visits[-1], 1, upto=4)               # the settled prefix 0..4 only
    assert held() == {v for v in visits if v <= 4}
    assert all(value == (atom in result.chosen) for atom, value in abducer.assumptions)   # as the map has them
