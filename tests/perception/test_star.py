import math

import pytest

from perception.star import DEADEND, MIDLINE, extract_star
from tests.perception import synthetic as syn

POSES = [(0.0, 0.0, 0.0), (0.5, 0.0, 0.0), (-0.3, 0.2, 1.0)]


def _star(world, poses=POSES, arrival=0.0):
    return extract_star(syn.lpm_at(world, poses), arrival_heading=arrival)


def _deg(star):
    return [round(math.degrees(d.heading_rad)) % 360 for d in star.dstates]


def _assert_reverse_symmetric(star):
    for i, d in enumerate(star.dstates):
        assert d.reverse_index != i
        assert star.dstates[d.reverse_index].reverse_index == i


def _assert_clockwise(star):
    headings = [d.heading_rad for d in star.dstates]
    total = sum((headings[i] - headings[(i + 1) % len(headings)]) % (2 * math.pi) for i in range(len(headings)))
    assert total == pytest.approx(2 * math.pi, abs=1e-6)  # one clockwise turn, no back-steps


def _near(angle_deg, target):
    return abs((angle_deg - target + 180) % 360 - 180) <= 10


def test_t_junction_has_one_through_and_one_terminating_fragment():
    star = _star(syn.corridor_t())
    assert star is not None and len(star.dstates) == 4
    _assert_reverse_symmetric(star)
    _assert_clockwise(star)
    laws = dict(zip(_deg(star), star.laws))
    east = next(d for d in laws if _near(d, 0))
    north = next(d for d in laws if _near(d, 90))
    assert laws[east] == MIDLINE and laws[north] == DEADEND
    assert star.num_fragments == 2
    assert _near(_deg(star)[0], 0)  # numbered from the arrival heading


def test_plus_crossing_has_two_through_fragments():
    star = _star(syn.corridor_plus())
    assert star.laws == (MIDLINE,) * 4
    assert star.num_fragments == 2
    _assert_reverse_symmetric(star)
    assert [_near(d, t) for d, t in zip(_deg(star), (0, 270, 180, 90))] == [True] * 4


def test_l_corner_has_two_terminating_fragments():
    star = _star(syn.corridor_l())
    assert len(star.dstates) == 4 and star.num_fragments == 2
    laws = dict(zip(_deg(star), star.laws))
    assert sorted(laws.values()) == [DEADEND, DEADEND, MIDLINE, MIDLINE]
    for d, law in laws.items():
        if _near(d, 0) or _near(d, 90):
            assert law == MIDLINE
    _assert_clockwise(star)


def test_dead_end_has_two_dstates():
    star = _star(syn.corridor_dead_end(), [(0.0, 0.0, 0.0), (1.0, 0.0, 3.0)])
    assert len(star.dstates) == 2
    assert sorted(star.laws) == [DEADEND, MIDLINE]
    out = next(d for d in star.dstates if d.law == MIDLINE)
    assert _near(math.degrees(out.heading_rad), 0)


def test_straight_corridor_is_no_place():
    assert _star(syn.corridor_straight()) is None


@pytest.mark.parametrize("world", [syn.corridor_with_door, syn.corridor_with_alcove])
def test_doors_and_alcoves_never_enter_the_star(world):
    star = _star(world())
    assert star is None or star.is_plain_corridor()


def test_arrival_heading_rotates_numbering():
    a = _star(syn.corridor_t(), arrival=0.0)
    b = _star(syn.corridor_t(), arrival=math.pi)
    assert _near(_deg(a)[0], 0) and _near(_deg(b)[0], 180)
    assert a.laws[0] == b.laws[2]


def test_star_is_deterministic():
    a = _star(syn.corridor_t())
    b = _star(syn.corridor_t())
    assert a.laws == b.laws and [d.heading_rad for d in a.dstates] == [d.heading_rad for d in b.dstates]


def test_gateways_stable_between_lpms_of_one_place():
    s1 = _star(syn.corridor_plus(), [(0.0, 0.0, 0.0)])
    s2 = _star(syn.corridor_plus(), [(0.4, -0.3, 0.7), (-0.2, 0.2, 2.0)])
    p1 = sorted(g.point for g in s1.gateways if g.opens_fragment)
    p2 = sorted(g.point for g in s2.gateways if g.opens_fragment)
    assert len(p1) == len(p2) == 4
    for a in p1:
        assert min(math.dist(a, b) for b in p2) < 0.5
