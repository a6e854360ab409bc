"""Axiom conformance of the LPM-mode encoding (SPEC section 2, A1-A7).

Each axiom gets a minimal fact set and a candidate map that only it rejects
(absent with every axiom on, present with just that axiom switched off by
``-c aN=0``), and a map it accepts. Read top to bottom, these tests state
the theory: what each axiom forbids, on the smallest trace that shows it.

Facts are written with the helpers of ``tests/asp_cases.py``: a crossing has
four midline dstates 90 degrees apart (0 and 2, 1 and 3 reverse), a dead end
dstate 0 out (midline) and 1 in (deadend), a corridor place two midlines.
"""
from __future__ import annotations

import tempfile

from asp_cases import (
    candidate_maps,
    corridor_place,
    crossing,
    dead_end,
    has_map,
    preferred_places,
    run_clingo,
    visit,
)

from bridge.abduce.abducer import solve
from bridge.abduce.program import ASP_DIR
from bridge.synthetic.examples import examples, t_world
from bridge.synthetic.graphrun import simulate

# ----------------------------------------------------------------- A1 local topology


def test_a1_rejects_a_visit_whose_control_laws_differ() -> None:
    # Two traces (no travel between them): a dead end and a corridor place.
    facts = dead_end(0) + corridor_place(1)
    for rotation in (0, 1):
        assert not has_map(facts, {1: (0, rotation)})
        assert has_map(facts, {1: (0, rotation)}, a1=0)


def test_a1_rejects_reverse_pairs_that_do_not_map_onto_reverse_pairs() -> None:
    facts = crossing(0) + visit(1, ["midline"] * 4, [(0, 1), (2, 3)])
    assert not any(has_map(facts, {1: (0, r)}) for r in range(4))
    assert has_map(facts, {1: (0, 0)}, a1=0)


def test_a1_rejects_different_radial_angles_within_head_tol() -> None:
    # Same laws and pairs, but angles 50/130 degrees instead of 90: no shared
    # frame is needed to see the difference, so it holds across traces.
    facts = crossing(0, 90) + visit(1, ["midline"] * 4, [(0, 2), (1, 3)], [90, 40, 270, 220])
    assert not any(has_map(facts, {1: (0, r)}) for r in range(4))
    assert has_map(facts, {1: (0, 0)}, a1=0)
    # Within head_tol (30): 70/110 degrees is the same star.
    near = crossing(0, 90) + visit(1, ["midline"] * 4, [(0, 2), (1, 3)], [90, 20, 270, 200])
    assert has_map(near, {1: (0, 0)})


def test_a1_accepts_equal_stars_and_every_symmetric_rotation() -> None:
    facts = crossing(0) + crossing(1)
    assert all(has_map(facts, {1: (0, r)}) for r in range(4))
    assert not has_map(dead_end(0) + dead_end(1), {1: (0, 1)})  # dead end: no symmetry
    assert has_map(dead_end(0) + dead_end(1), {1: (0, 0)})


# --------------------------------------------------------------------- A2, A3

# A crossing (visit 0, arrived facing north), east to a dead end (1), back
# west to the crossing (2, arrived facing west), east again to a dead end (3).
THERE_AND_BACK = (crossing(0, 90) + "travel(0,1,0).\n"
                  + visit(1, ["deadend", "midline"], [(0, 1)], [0, 180]) + "travel(1,1,0).\n"
                  + crossing(2, 180) + "travel(2,2,0).\n"
                  + visit(3, ["deadend", "midline"], [(0, 1)], [0, 180]))


def test_a2_rejects_one_departure_leading_to_two_places() -> None:
    # Visit 2 is the crossing (its west dstate 0 is the crossing's dstate 3):
    # leaving east twice must arrive at the same place, not at a new one.
    wrong = {2: (0, 3), 3: (3, 0)}
    assert not has_map(THERE_AND_BACK, wrong)
    assert has_map(THERE_AND_BACK, wrong, a2=0)
    assert has_map(THERE_AND_BACK, {2: (0, 3), 3: (1, 0)})


def test_a3_rejects_a_way_back_that_leads_elsewhere() -> None:
    # Travelling back along the corridor just travelled must lead to where
    # the robot came from: the return to a new place violates reversibility.
    facts = THERE_AND_BACK.split("travel(2,2,0).")[0]
    assert not has_map(facts, {2: (2, 0)})
    assert has_map(facts, {2: (2, 0)}, a3=0)
    assert has_map(facts, {2: (0, 3)})
    assert len(candidate_maps(facts)) == 1


# ------------------------------------------------------------------ A4 paths

def test_a4_rejects_a_dstate_facing_both_ways_along_its_path() -> None:
    # A corridor place whose travel arrives back at itself, on the reverse of
    # the dstate it left by: dstate 0 and its reverse would be one direction.
    # A5 already forbids this map (the place repeats), so A4 is shown with
    # A5 off (topology.lp checks A4 whenever A1, A2, A3 or A5 is off), on
    # the command line and on the library path.
    facts = corridor_place(0) + "travel(0,0,0).\n" + corridor_place(1)
    forced = facts + ":- not place(1,0). :- not rotation(1,1)."
    path = _write(forced)
    assert _models(run_clingo(path, "-c", "a5=0", "-n", "0", "--opt-mode=ignore")) == 0
    assert _models(run_clingo(path, "-c", "a5=0", "-c", "a4=0", "-n", "0",
                              "--opt-mode=ignore")) == 1
    assert not has_map(facts, {1: (0, 1)}, a5=0)
    assert has_map(facts, {1: (0, 1)}, a5=0, a4=0)
    assert not has_map(facts, {1: (0, 1)})  # and A5 alone rejects it too


def test_a4_paths_count_untravelled_fragments() -> None:
    # T-maze example: 4 places, the two paths W-J-E and S-J; the preference
    # counts A4 classes, and every dstate lies on exactly one path.
    out = run_clingo(_example("tmaze"))
    assert "Optimization: 4 2" in out
    on_path = [a for a in out.split() if a.startswith("on_path(")]
    nodes = [a.split(",(")[0] for a in on_path]
    assert len(nodes) == len(set(nodes)) == 2 + 4 + 2 + 2  # every dstate once


# ------------------------------------------------------------------ A5 order

def _ring(n_visits: int) -> str:
    """Corridor places, each travel continuing in the same direction."""
    facts = ""
    for v in range(n_visits):
        facts += corridor_place(v)
        if v + 1 < n_visits:
            facts += f"travel({v},0,0).\n"
    return facts


def test_a5_rejects_a_circular_path() -> None:
    facts = _ring(4)
    assert not has_map(facts, {3: (0, 0)})      # 0 -> 1 -> 2 -> back to 0
    assert has_map(facts, {3: (0, 0)}, a5=0)
    assert has_map(facts, {3: (3, 0)})


def test_a5_counts_segments_implied_by_a3() -> None:
    # Two traces along one corridor, each from place P to place Q, in
    # opposite directions. Putting both on the same two places closes the
    # walk P -> Q -> P only through a segment implied by A3, so A5 over
    # observed segments alone (here: with A3 off) would accept the map.
    facts = corridor_place(0) + "travel(0,0,0).\n" + corridor_place(1) \
        + corridor_place(2) + "travel(2,0,0).\n" + corridor_place(3)
    fold = {2: (0, 1), 3: (1, 1)}
    assert not has_map(facts, fold)
    assert has_map(facts, fold, a5=0)
    assert has_map(facts, fold, a3=0)
    assert has_map(facts, {2: (0, 0), 3: (1, 0)})  # same direction: one corridor


# -------------------------------------------------------------- A6 metrical

def _two_approaches(length_a: int, length_b: int) -> str:
    """Two traces, each from a dead end to a crossing, with given lengths."""
    return (dead_end(0) + f"travel(0,0,0). travel_length(0,{length_a}).\n" + crossing(1)
            + dead_end(2) + f"travel(2,0,0). travel_length(2,{length_b}).\n" + crossing(3))


def test_a6_rejects_one_segment_with_different_lengths() -> None:
    same_segment = {2: (0, 0), 3: (1, 0)}
    assert not has_map(_two_approaches(1000, 500), same_segment)
    assert has_map(_two_approaches(1000, 500), same_segment, a6=0)
    assert has_map(_two_approaches(1000, 1080), same_segment)


def test_a6_tolerance_is_the_larger_of_absolute_and_relative() -> None:
    same_segment = {2: (0, 0), 3: (1, 0)}
    facts = _two_approaches(1000, 1150)         # 150 cm apart
    assert has_map(facts, same_segment)          # 25 % of 1150 = 287 cm
    assert not has_map(facts, same_segment, len_rel=10)   # 115 cm, and 100 cm
    assert has_map(facts, same_segment, len_rel=10, len_abs=200)
    short = _two_approaches(200, 290)            # 90 cm apart, 25 % = 72 cm
    assert has_map(short, same_segment)          # within len_abs = 100 cm
    assert not has_map(short, same_segment, len_abs=50)


# -------------------------------------------------------------- A7 headings

def _plus_tour(ends: int, turn_per_return: int) -> str:
    """A crossing with four dead-end arms: from the crossing out to an arm
    end and back, ``ends`` times; the odometry frame turns by
    ``turn_per_return`` degrees between successive visits of the crossing."""
    route = [0]
    for arm in range(ends):
        route += [1 + arm % 4, 0]
    run = simulate(t_world(), [route], drift_deg_per_travel=0.0, length_noise=0.0,
                   heading_noise_deg=0.0)
    obs = run.obs
    crossing_visits = [v for v, p in enumerate(run.place_of) if p == 0]
    turn = {v: k * turn_per_return for k, v in enumerate(crossing_visits)}
    obs.headings = [h._replace(degrees=(h.degrees + turn.get(h.visit, 0)) % 360)
                    for h in obs.headings]
    return obs.to_text()


def test_a7_rejects_a_revisit_seen_at_other_headings() -> None:
    # Out and back (2 travels): the tolerance is 30 + 10*sqrt(2) = 44 degrees.
    assert preferred_places(_plus_tour(1, 40)) == 2
    assert preferred_places(_plus_tour(1, 47)) is None     # A2/A3 force the revisit
    assert preferred_places(_plus_tour(1, 47), a7=0) == 2


def test_a7_tolerance_grows_with_the_distance_between_visits() -> None:
    # Four returns, 12 degrees each: neighbouring visits are 12 apart, the
    # first and last 48 apart but 8 travels apart (tolerance 58 degrees).
    assert preferred_places(_plus_tour(4, 12)) == 5
    # The same 48 degrees after only 2 travels is too much.
    assert preferred_places(_plus_tour(1, 48)) is None
    # A tighter drift allowance rejects the long tour too: 30 + 2*sqrt(8) = 35.
    assert preferred_places(_plus_tour(4, 12), head_drift=2) is None


def test_a7_does_not_compare_visits_of_different_traces() -> None:
    # Two robots with frames 90 degrees apart still merge (asp/examples).
    ex = {e.name: e for e in examples()}["two_robots"]
    result = solve(ex.run.obs)
    assert result.unique
    assert result.map.place_of == ex.run.true_place_names()
    assert ex.run.frames_deg == (0.0, 90.0)


def test_a7_rules_out_the_aces_fold() -> None:
    # SPEC section 2: on the symmetric ACES floor with the 14-travel route,
    # A1-A6 alone fold the floor to 5 places; A7 makes the true map the
    # unique preferred map among 16 candidate maps.
    ex = {e.name: e for e in examples()}["aces_route"]
    folded = solve(ex.run.obs, consts={"a7": 0})
    assert folded.map.num_places == 5
    result = solve(ex.run.obs, count=True)
    assert result.candidates == 16 and not result.capped
    assert result.unique
    assert result.map.place_of == ex.run.true_place_names()
    assert (result.map.num_places, result.map.num_paths, result.map.num_segments) == (9, 6, 12)


# ---------------------------------------------------------------- preference

def test_preference_fewer_places_wins() -> None:
    # Around the block: closing the loop (4 places) against never closing it
    # (6 places); both are candidate maps, the 4-place map is preferred.
    ex = {e.name: e for e in examples()}["around_block"]
    maps = candidate_maps(ex.run.obs.to_text())
    sizes = sorted(len({p for p, _ in m.values()}) for m in maps)
    assert sizes == [4, 6]
    assert solve(ex.run.obs).map.num_places == 4


def test_each_answer_set_is_one_candidate_map() -> None:
    # No two answer sets share place/2 and rotation/2 (SPEC section 2).
    maps = candidate_maps(crossing(0) + crossing(1) + crossing(2))
    keys = [tuple(sorted(m.items())) for m in maps]
    assert len(keys) == len(set(keys))
    # Hand count, three crossings in three traces: if visit 1 is new, visit
    # 2 is new, at 0 (4 rotations) or at 1 (4): 9 maps; if visit 1 is at 0
    # (4 rotations), visit 2 is new or at 0 (4): 5 maps each, 20.  Total 29.
    assert len(maps) == 29


# ------------------------------------------------------------------- helpers

def _write(text: str) -> str:
    handle = tempfile.NamedTemporaryFile("w", suffix=".lp", delete=False)
    handle.write(text)
    handle.close()
    return handle.name


def _models(clingo_output: str) -> int:
    """The 'Models : N' count of a clingo run."""
    line = next(x for x in clingo_output.splitlines() if x.startswith("Models"))
    return int(line.split(":")[1].strip().rstrip("+"))


def _example(name: str) -> str:
    return str(ASP_DIR / "examples" / f"{name}.lp")
