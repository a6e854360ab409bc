"""Synthetic worlds (bridge.synthetic.graphworld, bridge.synthetic.gridoffice): stars, truth, and
facts that obey SPEC section 1."""
from __future__ import annotations

import math

import pytest

from bridge.abduce.abducer import solve
from bridge.facts.schema import TRAVEL_LAWS, Observations, parse_text
from bridge.facts.validate import validate
from bridge.synthetic.acesgrid import aces_grid, aces_routes, covering_routes
from bridge.synthetic.graphrun import multi_route_facts, route_facts, simulate
from bridge.synthetic.graphworld import GraphWorld, Place, corridor
from bridge.synthetic.gridoffice import frontier_route, office


def spec_violations(obs: Observations) -> list[str]:
    """Every breach of the SPEC section 1 rules in ``obs`` (empty when it obeys them)."""
    bad: list[str] = []
    laws: dict[int, dict[int, str]] = {}
    for d in obs.dstates:
        if d.index in laws.setdefault(d.visit, {}):
            bad.append(f"repeated dstate {d}")
        laws[d.visit][d.index] = d.law
    for v, star in laws.items():
        if sorted(star) != list(range(len(star))):
            bad.append(f"visit {v}: index gap {sorted(star)}")
    rev: dict[tuple[int, int], list[int]] = {}
    for r in obs.reverses:
        rev.setdefault((r.visit, r.first), []).append(r.second)
        if r.first == r.second:
            bad.append(f"reverse to itself {r}")
    for v, star in laws.items():
        for i in star:
            partners = rev.get((v, i), [])
            if len(partners) != 1:
                bad.append(f"visit {v} dstate {i}: partners {partners}")
            elif rev.get((v, partners[0])) != [i]:
                bad.append(f"visit {v} dstate {i}: reverse not symmetric")
    leaving: set[int] = set()
    arriving: set[int] = set()
    for t in obs.travels:
        if t.visit in leaving or t.to_visit in arriving:
            bad.append(f"two travels at one visit {t}")
        leaving.add(t.visit)
        arriving.add(t.to_visit)
        if t.to_visit not in laws:
            bad.append(f"travel to missing visit {t}")
            continue
        if laws[t.visit].get(t.dstate) not in TRAVEL_LAWS:
            bad.append(f"travel along a non-travelable dstate {t}")
        back = rev[(t.to_visit, t.arrival)][0]
        if laws[t.to_visit].get(back) not in TRAVEL_LAWS:
            bad.append(f"travel arrives on a dstate whose reverse is not travelable {t}")
    for x in obs.lengths:
        if x.cm <= 0 or x.visit not in leaving:
            bad.append(f"bad travel_length {x}")
    heads: dict[int, dict[int, int]] = {}
    for h in obs.headings:
        if not 0 <= h.degrees <= 359:
            bad.append(f"heading out of range {h}")
        heads.setdefault(h.visit, {})[h.index] = h.degrees
    for v, star in laws.items():
        hv = heads.get(v, {})
        if sorted(hv) != sorted(star):
            bad.append(f"visit {v}: headings for {sorted(hv)}, dstates {sorted(star)}")
            continue
        k = len(star)
        if len(set(hv.values())) != k:
            bad.append(f"visit {v}: repeated heading {hv}")
        if k >= 2:
            turn = sum((hv[i] - hv[(i + 1) % k]) % 360 for i in range(k))
            if turn != 360:
                bad.append(f"visit {v}: headings {hv} not clockwise")
    return bad


def t_junction() -> GraphWorld:
    """A T: place 0 at the junction, 1 west, 2 east, 3 north; 3 has a leftwall end."""
    places = (Place(0, 0), Place(-10, 0), Place(10, 0), Place(0, 8))
    return GraphWorld(places, (corridor(places, 0, 1), corridor(places, 0, 2),
                               corridor(places, 0, 3, law_b="leftwall")))


def test_t_junction_star_pairs_opposite_corridors_and_ends_the_stem() -> None:
    world = t_junction()
    star = world.stars[0]
    assert [round(math.degrees(d.heading)) for d in star] == [270, 180, 90, 0]
    assert [d.law for d in star] == ["deadend", "midline", "midline", "midline"]
    assert [d.reverse for d in star] == [2, 3, 0, 1]  # west/east pair, north/south-deadend pair
    assert [d.law for d in world.stars[3]] == ["leftwall", "deadend"]
    assert world.truth() == (4, 2, 2, 3)


def test_arrival_dstate_faces_along_travel() -> None:
    world = t_junction()
    # from the west end (1) east to the junction: arrive facing east (0 deg)
    q, e = world.step[(1, world.leave[(1, 0)])]
    assert q == 0 and round(math.degrees(world.stars[0][e].heading)) == 0
    # from the north end (3) south: arrive on the inward deadend dstate
    q, e = world.step[(3, world.leave[(3, 2)])]
    assert q == 0 and world.stars[0][e].law == "deadend"


def test_aces_truth_and_symmetry() -> None:
    world = aces_grid()
    assert world.truth() == (9, 6, 6, 12)
    assert {len(s) for s in world.stars} == {4}
    lengths = {c.length for c in world.corridors}
    assert lengths == {20.0}


def test_aces_covering_routes() -> None:
    assert aces_routes(0) == []  # four odd-degree places: a corner needs 15 travels
    routes = aces_routes(1)
    assert len(routes) == 580
    world = aces_grid()
    for r in routes[:50]:
        assert len(r) == 15 and r[0] == 1
        assert world.observed_truth([r]) == (9, 6, 6, 12)
    assert len(list(covering_routes(world, 0, 15))) == 1528


def test_route_facts_obey_spec_and_round_trip() -> None:
    world = aces_grid()
    route = aces_routes(1)[0]
    obs = route_facts(world, route, seed=3)
    assert spec_violations(obs) == []
    assert len(obs.visits()) == 15 and len(obs.travels) == 14
    assert all(t.arrival == 0 for t in obs.travels)  # numbered from the arrival dstate
    back = parse_text(obs.to_text())
    assert back.to_text() == obs.to_text()


def test_same_seed_same_bytes_other_seed_other_noise() -> None:
    world = aces_grid()
    route = aces_routes(3)[7]
    a = route_facts(world, route, seed=11).to_text()
    assert a == route_facts(world, route, seed=11).to_text()
    assert a != route_facts(world, route, seed=12).to_text()


def test_truth_of_run_rotations_map_stars() -> None:
    world = t_junction()
    run = simulate(world, [[1, 0, 3, 0, 2, 0, 1]], seed=1)
    assert run.place_of == (1, 0, 3, 0, 2, 0, 1)
    names = run.true_place_names()
    assert names == {0: 0, 1: 1, 2: 2, 3: 1, 4: 4, 5: 1, 6: 0}
    laws = {(d.visit, d.index): d.law for d in run.obs.dstates}
    rot = run.true_rotations()
    for v in range(7):
        p = names[v]
        k = run.obs_star_sizes[v]
        for i in range(k):
            assert laws[(v, i)] == laws[(p, (i + rot[v]) % k)]
    assert spec_violations(run.obs) == []


def test_headings_drift_but_keep_radial_angles() -> None:
    world = aces_grid()
    run = simulate(world, [aces_routes(1)[0]], drift_deg_per_travel=3.0, heading_noise_deg=0.0, seed=5)
    heads = {(h.visit, h.index): h.degrees for h in run.obs.headings}
    for v in range(15):
        gaps = {(heads[(v, i)] - heads[(v, (i + 1) % 4)]) % 360 for i in range(4)}
        assert gaps <= {89, 90, 91}  # radial angles survive drift up to rounding


def test_two_robots_round_robin_use_travel4_and_unrelated_frames() -> None:
    world = aces_grid()
    run = simulate(world, [[0, 1, 2, 5], [8, 7, 6]], schedule="round_robin", seed=2)
    assert run.trace_of == (0, 1, 0, 1, 0, 1, 0)
    text = run.obs.to_text()
    assert "travel(0,0,2,0)." in text and "travel(1,0,3,0)." in text
    assert run.frames_deg[0] == 0.0 and run.frames_deg[1] != 0.0
    assert spec_violations(run.obs) == []
    assert world.observed_truth(run.routes) == (7, 9, 3, 5)


def test_kidnap_sequential_trace() -> None:
    world = aces_grid()
    obs = multi_route_facts(world, [[0, 1, 2], [4, 5]], seed=4)
    assert [(t.visit, t.to_visit) for t in obs.travels] == [(0, 1), (1, 2), (3, 4)]
    assert spec_violations(obs) == []


@pytest.mark.parametrize("places, pairs, message", [
    ((Place(0, 0), Place(1, 0)), [(0, 0)], "itself"),
    ((Place(0, 0), Place(1, 0)), [(0, 1), (1, 0)], "second corridor"),
    ((Place(0, 0), Place(1, 0)), [(0, 5)], "out of range"),
    ((Place(0, 0), Place(10, 0), Place(10, 0.3)), [(0, 1), (0, 2)], "apart"),
])
def test_bad_worlds_are_rejected(places, pairs, message) -> None:
    with pytest.raises(ValueError, match=message):
        GraphWorld(places, tuple(corridor(places, a, b) if b < len(places) else (a, b, 1.0)
                                 for a, b in pairs))


def test_bad_law_and_bad_route_are_rejected() -> None:
    places = (Place(0, 0), Place(1, 0))
    with pytest.raises(ValueError, match="control law"):
        GraphWorld(places, (corridor(places, 0, 1, law_a="deadend"),))
    with pytest.raises(ValueError, match="no corridor"):
        route_facts(aces_grid(), [0, 4])


def test_circular_path_is_rejected() -> None:
    # a regular 24-gon: every corner pairs its two corridors (165 deg apart)
    places = tuple(Place(10 * math.cos(2 * math.pi * k / 24), 10 * math.sin(2 * math.pi * k / 24))
                   for k in range(24))
    with pytest.raises(ValueError, match="circular"):
        GraphWorld(places, tuple(corridor(places, k, (k + 1) % 24) for k in range(24)))


# ------------------------------------------------------------ grid offices


@pytest.mark.parametrize("n, seed, visits", [(5, 2, 55), (8, 1, 150)])
def test_office_sizes_and_full_coverage(n: int, seed: int, visits: int) -> None:
    world, route = office(n, seed)
    assert len(route) == visits
    assert world.observed_truth([route]) == world.truth()  # every corridor travelled
    assert len(world.places) == n * n + n - 1  # grid plus n - 1 spurs
    ends = [law for c in world.corridors for law in (c.law_a, c.law_b)]
    walls = sum(law != "midline" for law in ends)
    assert walls == round(len(ends) / 3)


def test_office_is_deterministic_and_facts_obey_spec() -> None:
    world, route = office(5, 2)
    again, route2 = office(5, 2)
    assert world == again and route == route2
    obs = simulate(world, [route], seed=7).obs
    assert spec_violations(obs) == []
    assert obs.to_text() == simulate(again, [route2], seed=7).obs.to_text()
    laws = {d.law for d in obs.dstates}
    assert laws == {"midline", "leftwall", "rightwall", "deadend"}


def test_frontier_route_only_moves_along_corridors() -> None:
    world = aces_grid()
    route = frontier_route(world, 0)
    assert all(world.corridor_between(a, b) >= 0 for a, b in zip(route, route[1:]))
    assert world.observed_truth([route]) == (9, 6, 6, 12)


def test_generated_facts_pass_the_project_validator() -> None:
    world, route = office(5, 2)
    assert validate(simulate(world, [route], seed=0).obs) == []
    two = simulate(aces_grid(), [[0, 1, 2, 5], [8, 7, 6]], schedule="round_robin", seed=2)
    assert validate(two.obs) == []


def test_aces_route_true_map_is_unique_preferred_with_headings_only() -> None:
    """SPEC A7 on generated facts: with headings the true 9-place map is the
    unique preferred map of this 14-travel route; without them the floor folds
    onto its 180-degree image (5 places)."""
    route = (1, 0, 3, 4, 1, 2, 5, 4, 7, 4, 5, 8, 7, 6, 3)
    run = simulate(aces_grid(), [route], seed=0)
    with_headings = solve(run.obs, count=True)
    assert with_headings.unique and with_headings.candidates == 16
    assert with_headings.map.place_of == run.true_place_names()
    assert (with_headings.map.num_places, with_headings.map.num_paths,
            with_headings.map.num_segments) == (9, 6, 12)
    blind = simulate(aces_grid(), [route], seed=0).obs
    blind.headings = []
    assert solve(blind).map.num_places == 5
