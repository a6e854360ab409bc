"""Conformance tests of the classic view mode, asp/views.lp (SPEC section 3).

A candidate map in this mode is an identification of steps with dstates:
``dstate_of(T,S)``, step T is the dstate first seen at step S.  Each test
below is a tiny trace a person can check by hand.  For every axiom V1-V9
there is an identification that the axiom rejects, shown by switching the
axiom off (``-c vN=0``): the identification is absent with every axiom on and
present with the axiom off.  ``restored_by`` lists EVERY single switch whose
removal brings the identification back: just the axiom itself, plus, for V4,
V7 and V9, the definition their judgement stands on (V3 says which visits are
one place, V5 which chains are one path; without them nothing is merged and
the fault cannot be seen).  Each axiom also gets a trace it accepts.

Traces are written compactly: ``trace("a", "turn_left", "a", ...)``
alternates views and actions.
"""
from __future__ import annotations

import clingo
import pytest

from bridge.synthetic.viewgen import ACES_ROUTE, aces_exploration, aces_world, grid_view
from bridge.synthetic.viewmeasure import measure
from bridge.synthetic.viewworld import ViewWorldError, classic_exploration, plan_turns

VIEWS_LP = "asp/views.lp"
SWITCHES = [f"v{i}" for i in range(1, 10)]
L, R, A, T = "turn_left", "turn_right", "turn_around", "travel"

Identification = tuple[int, ...]   # the first step of the dstate of each step, in step order


def trace(*items: str) -> str:
    """Facts for an alternating sequence view, action, view, ..., view."""
    views, acts = items[0::2], items[1::2]
    assert len(views) == len(acts) + 1, "a trace starts and ends with a view"
    facts = [f"view({t},{w})." for t, w in enumerate(views)]
    facts += [f"act({t},{a})." for t, a in enumerate(acts)]
    return " ".join(facts)


def _control(facts: str, off: tuple[str, ...] = (), extra: tuple[str, ...] = ()) -> clingo.Control:
    args = ["--warn=none", *extra]
    for name in off:
        args += ["-c", f"{name}=0"]
    ctl = clingo.Control(args)
    ctl.load(VIEWS_LP)
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    return ctl


def _ident(symbols: list[clingo.Symbol]) -> Identification:
    pairs = sorted((s.arguments[0].number, s.arguments[1].number)
                   for s in symbols if s.name == "dstate_of")
    return tuple(first for _, first in pairs)


def maps(facts: str, off: tuple[str, ...] = ()) -> list[Identification]:
    """Every candidate map (as an identification), with the switches ``off``."""
    ctl = _control(facts, off, ("0", "--opt-mode=ignore"))
    found: list[Identification] = []
    ctl.solve(on_model=lambda m: found.append(_ident(m.symbols(shown=True))))
    return found


def preferred(facts: str) -> tuple[list[int], list[Identification]]:
    """The optimal cost (places, dstates, paths) and every optimal map."""
    ctl = _control(facts, (), ("0", "--opt-mode=optN"))
    best: list[tuple[list[int], Identification]] = []
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if model.optimality_proven:
                best.append((list(model.cost), _ident(model.symbols(shown=True))))
    assert best, "no preferred map"
    return best[0][0], sorted(i for _, i in best)


def restored_by(facts: str, ident: Identification) -> set[str]:
    """The switches whose removal (alone) makes ``ident`` a candidate map."""
    assert ident not in maps(facts), f"{ident} is a candidate with every axiom on"
    return {name for name in SWITCHES if ident in maps(facts, (name,))}


# ---------------------------------------------------------------------------
# V1 .. V9: what each axiom rejects and what it accepts.
# ---------------------------------------------------------------------------

def test_v1_identified_steps_have_the_same_view() -> None:
    # Two left turns; step 2 sees b, step 0 saw a: step 2 cannot be step 0's dstate.
    rejected = trace("a", L, "a", L, "b")
    assert restored_by(rejected, (0, 1, 0)) == {"v1"}
    assert (0, 1, 0) in maps(trace("a", L, "a", L, "a"))


def test_v2_same_dstate_and_action_lead_to_the_same_dstate() -> None:
    # Three left turns: if step 2 is step 0's dstate, the next left turn must
    # reach step 1's dstate again, not a new one.
    facts = trace("a", L, "a", L, "a", L, "a")
    assert restored_by(facts, (0, 1, 0, 3)) == {"v2"}
    assert (0, 1, 0, 1) in maps(facts)


def test_v3_visits_sharing_a_dstate_are_one_place() -> None:
    # turn, travel, turn.  If step 3 is step 0's dstate, the two visits are
    # one place: then the travel stays in the place (V4 rejects) and steps 1
    # and 2 face the same way on one path at one place as two dstates (V8
    # rejects).  Only without V3 (no merging of visits) is the map possible.
    facts = trace("a", L, "a", T, "a", L, "a")
    assert restored_by(facts, (0, 1, 2, 0)) == {"v3"}
    # Accepted: a round trip that comes back to the first dstate merges the
    # first and last visits into one place.
    round_trip = trace("a", T, "a", A, "a", T, "a", A, "a")
    assert (0, 1, 2, 3, 0) in maps(round_trip)


def test_v4_a_travel_changes_the_place() -> None:
    # One travel arriving at the dstate it left: both visits would be one place.
    facts = trace("a", T, "a")
    assert restored_by(facts, (0, 0)) == {"v4", "v3"}
    assert maps(facts) == [(0, 1)]


def test_v5_chains_sharing_a_dstate_are_one_path() -> None:
    # travel, turn_left, travel; step 2 is step 1's dstate and step 3 is step 0's.
    # Then the two chains (0,1) and (2,3) are one path, so the left turn stays
    # on its path (V7 rejects) and the two travels go A -> B -> A one way along
    # it (V9 rejects).  Without V5 (every chain its own path) it is possible.
    facts = trace("a", T, "a", L, "a", T, "a")
    assert restored_by(facts, (0, 1, 1, 0)) == {"v5"}
    # Accepted: the round trip puts all its steps on one path.
    round_trip = trace("a", T, "a", A, "a", T, "a", A, "a")
    assert (0, 1, 2, 3, 0) in maps(round_trip)


def test_v6_no_dstate_faces_both_ways() -> None:
    # A turn_around faces the other way along the same path: never the same dstate.
    facts = trace("a", A, "a")
    assert restored_by(facts, (0, 0)) == {"v6"}
    # Accepted: turning around twice faces the first way again.
    assert maps(trace("a", A, "a", A, "a")) == [(0, 1, 0)]


def test_v6_across_chains() -> None:
    # Chains (0) and (1,2) are joined through dstate 0 = step 1; step 2, a
    # turn_around away from step 1, cannot also be dstate 0.
    facts = trace("a", L, "a", A, "a")
    assert (0, 0, 0) in maps(facts, ("v6", "v7"))
    assert (0, 0, 0) not in maps(facts, ("v7",))


def test_v7_side_turns_end_on_another_path() -> None:
    facts = trace("a", L, "a")
    assert restored_by(facts, (0, 0)) == {"v7", "v5"}
    assert maps(facts) == [(0, 1)]


def test_v8_one_dstate_per_place_path_and_direction() -> None:
    # Turning around twice: step 2 faces the way step 0 faced on the same path
    # at the same place, so it is step 0's dstate, not a new one.
    facts = trace("a", A, "a", A, "a")
    assert restored_by(facts, (0, 1, 2)) == {"v8"}
    assert maps(facts) == [(0, 1, 0)]


def test_v9_places_are_strictly_ordered_along_a_path() -> None:
    # Two travels straight on: A -> B -> A in one direction of one path is a
    # circular order.
    facts = trace("a", T, "a", T, "a")
    assert restored_by(facts, (0, 1, 0)) == {"v9", "v3"}
    # Accepted: there and back again, facing the other way on the way back.
    round_trip = trace("a", T, "a", A, "a", T, "a", A, "a")
    assert (0, 1, 2, 3, 0) in maps(round_trip)


# ---------------------------------------------------------------------------
# Counts a person can check, and one answer set per identification.
# ---------------------------------------------------------------------------

def test_count_four_left_turns() -> None:
    # Five steps at one place, one view.  V8 makes each path one dstate, V7
    # makes consecutive dstates differ and V2 makes the dstate sequence follow
    # a successor function: all distinct (1), a cycle of 2, 3 or 4 from the
    # start (3), or a tail then a cycle: 0 1 2 1 2, 0 1 2 3 1, 0 1 2 3 2 (3).
    found = maps(trace("a", L, "a", L, "a", L, "a", L, "a"))
    assert sorted(found) == sorted([
        (0, 1, 2, 3, 4), (0, 1, 0, 1, 0), (0, 1, 2, 0, 1), (0, 1, 2, 3, 0),
        (0, 1, 2, 1, 2), (0, 1, 2, 3, 1), (0, 1, 2, 3, 2)])


def test_count_round_trip() -> None:
    # A -> B, turn around, B -> A', turn around.  Parities along the single
    # chain: 0 0 1 1 0, so only steps of equal parity may be one dstate (V6);
    # 1=0, 4=1 and 3=2 make a travel stay in its place (V4).  Left: step 4
    # new (3 places) or step 4 = step 0 (back at A: 2 places).
    assert sorted(maps(trace("a", T, "a", A, "a", T, "a", A, "a"))) == [
        (0, 1, 2, 3, 0), (0, 1, 2, 3, 4)]
    # A different last view leaves only the map with three places.
    assert maps(trace("a", T, "a", A, "a", T, "a", A, "b")) == [(0, 1, 2, 3, 4)]


@pytest.mark.parametrize("name,count,best", [
    ("views_round_trip.lp", 2, [(0, 1, 2, 3, 0)]),
    ("views_four_turns.lp", 7, [(0, 1, 0, 1, 0)]),
    ("views_places_first.lp", 5, [(0, 1, 2, 3, 4, 5, 0)]),
])
def test_examples_as_documented(name: str, count: int, best: list[Identification]) -> None:
    with open(f"asp/examples/{name}", encoding="utf-8") as handle:
        facts = handle.read()
    assert len(maps(facts)) == count
    assert preferred(facts)[1] == best


def test_each_answer_set_is_one_identification() -> None:
    facts = trace("a", L, "a", T, "a", A, "a", L, "a", T, "a", A, "a")
    found = maps(facts)
    assert len(found) == len(set(found)) > 1


def test_no_view_facts_no_atoms() -> None:
    # LPM-mode facts only: views.lp grounds nothing and shows nothing.
    ctl = _control("dstate(0,0,midline). dstate(0,1,midline). reverse(0,0,1). reverse(0,1,0).",
                   (), ("0",))
    shown: list[list[clingo.Symbol]] = []
    ctl.solve(on_model=lambda m: shown.append(list(m.symbols(shown=True))))
    assert shown == [[]]
    assert not [a for a in ctl.symbolic_atoms if a.symbol.name.startswith("v_")]


# ---------------------------------------------------------------------------
# Preference: fewest places, then fewest dstates, then fewest paths.
# ---------------------------------------------------------------------------

def test_preference_round_trip_prefers_fewer_places() -> None:
    cost, best = preferred(trace("a", T, "a", A, "a", T, "a", A, "a"))
    assert cost == [2, 4, 1] and best == [(0, 1, 2, 3, 0)]


def test_preference_places_before_dstates() -> None:
    # travel, three left turns, travel, turn_around.  Map "back at the start"
    # (step 6 = step 0): 2 places, 6 dstates, 3 paths.  Map "the turns went
    # round" (3 = 1, 4 = 2): 3 places, 5 dstates, 2 paths.  Places come first.
    facts = trace("a", T, "a", L, "a", L, "a", L, "a", T, "a", A, "a")
    assert (0, 1, 2, 1, 2, 5, 6) in maps(facts)
    cost, best = preferred(facts)
    assert cost == [2, 6, 3] and best == [(0, 1, 2, 3, 4, 5, 0)]


def test_preference_paths_break_ties() -> None:
    # One place, four dstates either way; the maps with 2 paths beat those with 3.
    facts = trace("a", A, "a", L, "a", L, "a", L, "a", A, "a")
    assert (0, 1, 2, 3, 1, 0) in maps(facts)          # 1 place, 4 dstates, 3 paths
    cost, best = preferred(facts)
    assert cost == [1, 4, 2]
    assert best == sorted([(0, 1, 2, 1, 2, 5), (0, 1, 2, 0, 2, 5), (0, 1, 2, 0, 4, 2)])


def test_shown_atoms_of_the_round_trip() -> None:
    ctl = _control(trace("a", T, "a", A, "a", T, "a", A, "a"), (), ("0", "--opt-mode=optN"))
    shown: list[set[str]] = []
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if model.optimality_proven:
                shown.append({str(s) for s in model.symbols(shown=True)})
    assert len(shown) == 1
    atoms = shown[0]
    assert {a for a in atoms if a.startswith("place")} == {
        "place(0,0)", "place(1,1)", "place(2,1)", "place(3,0)", "place(4,0)"}
    # One path, named by its smallest (place, dstate) node (0,0).
    assert {a for a in atoms if a.startswith("on_path")} == {
        "on_path(0,0,(0,0),pos)", "on_path(0,3,(0,0),neg)",
        "on_path(1,1,(0,0),pos)", "on_path(1,2,(0,0),neg)"}
    assert {a for a in atoms if a.startswith("segment")} == {
        "segment(0,0,1,1)", "segment(1,2,0,3)"}


# ---------------------------------------------------------------------------
# bridge/synthetic/viewgen.py: the classic exploration of ACES.
# ---------------------------------------------------------------------------

def test_grid_views() -> None:
    # South-west corner, corridors north and east.
    assert [grid_view({"n", "e"}, d) for d in "nesw"] == ["ar", "la", "l", "r"]
    assert grid_view(set(), "n") == "blocked"


def test_aces_world_and_route() -> None:
    world = aces_world()
    assert len(world.places) == 9 and world.num_segments() == 12
    covered = {frozenset(p) for p in zip(ACES_ROUTE, ACES_ROUTE[1:])}
    assert len(ACES_ROUTE) - 1 == 14 and len(covered) == 12
    trace_ = aces_exploration()
    assert trace_.travels == 14
    assert len(set(trace_.nodes)) == 36          # every dstate of every place seen


def test_exploration_turns_to_every_dstate_before_travelling() -> None:
    trace_ = aces_exploration()
    visit: list[tuple[str, str]] = [trace_.nodes[0]]
    for act, node in zip(trace_.acts, trace_.nodes[1:]):
        if act == "travel":
            assert {d for _, d in visit} == {"n", "e", "s", "w"}
            turned_around = {frozenset((visit[i][1], visit[i + 1][1]))
                             for i in range(len(visit) - 1)}
            assert {frozenset("ns"), frozenset("ew")} <= turned_around
            visit = []
        visit.append(node)


def test_plan_turns_is_shortest() -> None:
    place = aces_world().places["c"]
    assert plan_turns(place, "n", "n") == [A, R, A, L]      # n s w e n
    assert plan_turns(place, "n", "e") == [A, R, A]         # n s w e


def test_true_map_is_a_candidate_and_not_preferred_on_aces_prefix() -> None:
    # After 4 travels the classic mode already folds the symmetric floor: the
    # true map (4 places) is consistent but not preferred (3 places).
    m = measure(aces_exploration().prefix(4), cap=10_000)
    assert m.candidates == 100 and not m.capped
    assert m.true_consistent and m.true_cost == (4, 16, 4)
    assert m.optimum == (3, 15, 4) and not m.preferred_is_true


def test_counts_before_the_eighth_travel_exceed_the_seed_figure() -> None:
    # The seed (section 4.4): over 5,000 consistent maps before the 8th travel.
    m = measure(aces_exploration().prefix(7), cap=100_000, optimize=False)
    assert m.candidates == 7260


@pytest.mark.slow
def test_full_aces_route_reaches_the_cap() -> None:
    m = measure(aces_exploration(), cap=100_000)
    assert m.capped and m.true_consistent and m.true_cost == (9, 36, 6)
    assert not m.preferred_is_true


def test_bad_route_is_refused() -> None:
    with pytest.raises(ViewWorldError):
        classic_exploration(aces_world(), ["sw", "c"], "n")
