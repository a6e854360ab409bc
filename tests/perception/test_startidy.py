"""perception.startidy: stars made valid SPEC section 1 observations, on hand-made stars."""
import math

from perception.gateways import Gateway
from perception.star import Star, StarDstate
from perception.startidy import dstate_near, tidy_star, with_travel_dstate

GW = Gateway((0.0, 0.0), ((0.0, -1.0), (0.0, 1.0)), 0.0, 2.0, True, 0, 0)


def star(*ds) -> Star:
    """dstates as (heading_deg, law, reverse_index, outward, fragment), clockwise."""
    return Star(tuple(StarDstate(math.radians(h), law, rev, GW, out, frag) for h, law, rev, out, frag in ds),
                (0.0, 0.0), (GW,))


def test_laws_are_coarse_outward_midline_inward_deadend():
    s = star((90, "none", 1, True, 0), (270, "none", 0, False, 0), (200, "leftwall", 3, True, 1),
             (20, "rightwall", 2, True, 1))
    tidy, notes = tidy_star(s, math.radians(15))
    assert tidy.laws == ("midline", "deadend", "midline", "midline") and notes == []


def test_a_fragment_ending_here_in_the_direction_of_another_is_dropped():
    # T junction read twice over: a through fragment 0/180 and a stub whose inward dstate is at 5 deg
    s = star((185, "midline", 3, True, 0), (90, "midline", 2, True, 1), (5, "deadend", 1, False, 1),
             (0, "midline", 0, True, 0))
    tidy, notes = tidy_star(s, math.radians(15))
    assert [round(math.degrees(d.heading_rad)) % 360 for d in tidy.dstates] == [185, 0]
    assert [d.reverse_index for d in tidy.dstates] == [1, 0] and {d.fragment for d in tidy.dstates} == {0}
    assert any("dropped a path fragment" in n for n in notes)


def test_well_separated_fragments_are_kept_unchanged():
    s = star((180, "midline", 2, True, 0), (90, "midline", 3, True, 1), (0, "midline", 0, True, 0),
             (270, "deadend", 1, False, 1))
    tidy, notes = tidy_star(s, math.radians(15))
    assert tidy == s and notes == []  # already coarse: unchanged


def test_a_travel_is_tied_only_within_the_tolerance_and_only_to_usable_dstates():
    s = star((180, "midline", 2, True, 0), (90, "midline", 3, True, 1), (0, "midline", 0, True, 0),
             (270, "deadend", 1, False, 1))
    tol = math.radians(60)
    assert dstate_near(s.dstates, math.radians(80), tol, arriving=False) == 1
    assert dstate_near(s.dstates, math.radians(260), tol, arriving=False) is None  # deadend: cannot leave
    assert dstate_near(s.dstates, math.radians(260), tol, arriving=True) == 3  # came in through 90
    assert dstate_near(s.dstates, math.radians(135), math.radians(30), arriving=False) is None
    assert dstate_near(s.dstates, None, tol, arriving=False) is None


def test_a_fragment_said_to_end_here_goes_through_when_the_robot_drove_on():
    # L corner read as two ending fragments: out 180 / in 0, out 90 / in 270; the robot drives on east
    s = star((180, "midline", 3, True, 0), (90, "midline", 2, True, 1), (270, "deadend", 1, False, 1),
             (0, "deadend", 0, False, 0))
    fixed, note = with_travel_dstate(s, math.radians(5), math.radians(60), arriving=False)
    assert note and "goes through" in note
    k = dstate_near(fixed.dstates, math.radians(5), math.radians(60), arriving=False)
    assert k is not None and fixed.dstates[k].law == "midline" and fixed.dstates[k].outward


def test_a_fragment_seen_nowhere_is_added_where_the_robot_came_in():
    # a dead end read without the corridor the robot came along from the south (heading north)
    s = star((0, "midline", 1, True, 0), (180, "deadend", 0, False, 0))
    fixed, note = with_travel_dstate(s, math.radians(90), math.radians(60), arriving=True)
    assert note and "added" in note and len(fixed.dstates) == 4
    headings = [round(math.degrees(d.heading_rad)) % 360 for d in fixed.dstates]
    assert headings == [0, 270, 180, 90]  # clockwise, from the old dstate 0
    j = dstate_near(fixed.dstates, math.radians(90), math.radians(60), arriving=True)
    assert fixed.dstates[j].law == "deadend" and fixed.dstates[fixed.dstates[j].reverse_index].law == "midline"
    assert all(fixed.dstates[d.reverse_index].reverse_index == i for i, d in enumerate(fixed.dstates))
    # nothing to repair when a usable dstate is there; no repair that would clash
    assert with_travel_dstate(s, 0.0, math.radians(60), arriving=False) == (s, None)
