"""Built-in worlds: ground truth matches geometry; stored JSON matches the code."""
import math
import os

import numpy as np
import pytest

from perception.angles import TAU, angle_diff
from sim.laws import TERMINAL_LAWS, TRAVEL_LAWS, geometric_law
from sim.truth import GroundTruth, TrueDstate, TruePlace, num_paths, num_segments
from sim.worlds import BUILTIN, HERE, build, load

NAMES = list(BUILTIN) + ["random-office:3:0", "random-office:4:1", "random-office:5:2"]


@pytest.fixture(scope="module", params=NAMES)
def world(request):
    return load(request.param)


def test_places_are_in_free_space(world):
    for p in world.truth.places:
        assert world.is_free(p.x, p.y, 0.5), (world.name, p)


def test_stars_are_clockwise_with_symmetric_opposite_reverses(world):
    for p in world.truth.places:
        heads = [d.heading for d in p.star]
        assert all(0 <= h < TAU for h in heads)
        assert heads == sorted(heads, reverse=True), p     # clockwise: headings decrease
        for i, d in enumerate(p.star):
            assert d.reverse != i and p.star[d.reverse].reverse == i
            assert angle_diff(p.star[d.reverse].heading, d.heading + math.pi) < 1e-6
            assert d.law in TRAVEL_LAWS + TERMINAL_LAWS
            # a fragment has at least one travelable direction
            assert d.law in TRAVEL_LAWS or p.star[d.reverse].law in TRAVEL_LAWS


def test_stored_laws_are_the_law_rule_recomputed_from_geometry(world):
    for p in world.truth.places:
        for d in p.star:
            assert geometric_law(world.walls, p.x, p.y, d.heading) == d.law, (world.name, p.id, d)


def test_segments_are_free_straight_corridors_between_their_places(world):
    truth = world.truth
    for a, da, b, db in truth.segments:
        pa, pb = truth.places[a], truth.places[b]
        h = math.atan2(pb.y - pa.y, pb.x - pa.x)
        assert angle_diff(pa.star[da].heading, h) < 1e-6          # leaves a towards b
        assert angle_diff(pb.star[db].heading, h) < 1e-6          # arrives facing along the travel
        assert pa.star[da].law in TRAVEL_LAWS                # leaving along a travelable dstate
        assert pb.star[pb.star[db].reverse].law in TRAVEL_LAWS   # came in through a travelable one
        for t in np.linspace(0, 1, 60):
            x, y = pa.x + t * (pb.x - pa.x), pa.y + t * (pb.y - pa.y)
            assert world.clearance(x, y) > 0.5, (world.name, a, b, t)
    keys = [tuple(sorted([(a, da), (b, db)])) for a, da, b, db in truth.segments]
    assert len(keys) == len(set(keys))                       # each undirected segment once


def test_other_places_are_not_on_a_segment(world):
    truth = world.truth
    for a, _, b, _ in truth.segments:
        pa, pb = truth.places[a], truth.places[b]
        L = math.hypot(pb.x - pa.x, pb.y - pa.y)
        for q in truth.places:
            if q.id in (a, b):
                continue
            t = ((q.x - pa.x) * (pb.x - pa.x) + (q.y - pa.y) * (pb.y - pa.y)) / L ** 2
            off = abs((q.x - pa.x) * (pb.y - pa.y) - (q.y - pa.y) * (pb.x - pa.x)) / L
            assert not (0 < t < 1 and off < 1.0)


def test_aces_is_the_seed_floor():
    t = load("aces").truth
    assert (len(t.places), t.num_paths(), t.num_segments()) == (9, 6, 12)
    assert sum(len(p.star) for p in t.places) == 36
    laws = {p.id: sorted(d.law for d in p.star) for p in t.places}
    for corner in (0, 2, 6, 8):
        assert laws[corner] == ["deadend", "deadend", "midline", "midline"]
    for tee in (1, 3, 5, 7):
        assert laws[tee] == ["deadend", "midline", "midline", "midline"]
    assert laws[4] == ["midline"] * 4
    assert t.num_paths(untravelled=True) == 6


def test_small_worlds_topology():
    tm = load("tmaze").truth
    assert (len(tm.places), tm.num_paths(), tm.num_segments()) == (4, 2, 3)
    ab = load("around-the-block").truth
    assert (len(ab.places), ab.num_paths(), ab.num_segments()) == (4, 4, 4)
    stars = {tuple(d.law for d in p.star) for p in ab.places}
    assert len({tuple(sorted(s)) for s in stars}) == 1          # four identical corners
    ao = load("aliased-office").truth
    junctions = [p for p in ao.places if len(p.star) == 4 and all(d.law == "midline" for d in p.star)]
    ends = [p for p in ao.places if len(p.star) == 2]
    assert len(junctions) == 9 and len(ends) == 12               # all alike in their kind


def test_random_offices_are_varied_and_reproducible():
    a, b = build("random-office:4:1"), build("random-office:4:1")
    assert np.array_equal(a.walls, b.walls) and a.truth == b.truth
    c = build("random-office:4:2")
    assert not (len(c.walls) == len(a.walls) and np.allclose(c.walls, a.walls))
    laws = {d.law for p in a.truth.places for d in p.star}
    assert {"midline", "deadend", "none"} <= laws                 # corridors, dead ends, halls


def test_stored_json_worlds_match_the_code():
    for name in BUILTIN:
        assert os.path.exists(os.path.join(HERE, f"{name}.json"))
        stored, built = load(name), build(name)
        assert np.allclose(stored.walls, built.walls, atol=1e-6)
        assert stored.truth == built.truth
        assert stored.start == pytest.approx(built.start)


def test_truth_counts_and_round_trip():
    # a corridor from a dead end at 0 (north out) to a dead end at 1 (south out)
    star0 = (TrueDstate(3 * math.pi / 2, "deadend", 1), TrueDstate(math.pi / 2, "midline", 0))
    star1 = (TrueDstate(3 * math.pi / 2, "midline", 1), TrueDstate(math.pi / 2, "deadend", 0))
    t = GroundTruth((TruePlace(0, 0.0, 0.0, star0), TruePlace(1, 0.0, 5.0, star1)), ((0, 1, 1, 1),))
    assert num_segments(t) == 1 and num_paths(t) == 1 and num_paths(t, untravelled=True) == 1
    assert GroundTruth.from_dict(t.to_dict()) == t
    lone = GroundTruth(t.places + (TruePlace(2, 9.0, 9.0, star0),), t.segments)
    assert num_paths(lone) == 1 and num_paths(lone, untravelled=True) == 2


def test_truth_place_and_dstate_lookup():
    t = load("aces").truth
    assert t.place_at(0.3, -0.2) == 4 and t.place_at(10.0, 10.0) is None
    assert t.place_at(-19.5, 19.6) == 0
    east = t.dstate_at(0, 0.05)
    assert t.places[0].star[east].law == "midline" and t.places[0].star[east].heading == 0.0
    assert t.places[0].star[t.dstate_at(0, math.pi)].law == "deadend"
