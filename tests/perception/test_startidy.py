"""perception.startidy: stars made valid SPEC section 1 observations, on hand-made stars."""
import math

from perception.gateways import Gateway
from perception.star import Star, StarDstate
from perception.startidy import dstate_near, tidy_star

GW = Gateway((0.0, 0.0), ((0.0, -1.0), (0.0, 1.0)), 0.0, 2.0, True, 0, 0)


def star(*ds) -> Star:
    """dstates as (heading_deg, law, reverse_index, outward, fragment), clockwise."""
    return Star(tuple(StarDstate(math.radians(h), law, rev, GW, out, frag) for h, law, rev, out, frag in ds),
                (0.0, 0.0), (GW,))


def test_outward_none_is_midline_and_inward_none_stays():
    s = star((90, "none", 1, True, 0), (270, "none", 0, False, 0))
    tidy, notes = tidy_star(s, math.radians(15))
    assert tidy.laws == ("midline", "none") and len(notes) == 1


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
    assert tidy == s and notes == []


def test_a_travel_is_tied_only_within_the_tolerance_and_only_to_usable_dstates():
    s = star((180, "midline", 2, True, 0), (90, "midline", 3, True, 1), (0, "midline", 0, True, 0),
             (270, "deadend", 1, False, 1))
    tol = math.radians(60)
    assert dstate_near(s.dstates, math.radians(80), tol, arriving=False) == 1
    assert dstate_near(s.dstates, math.radians(260), tol, arriving=False) is None  # deadend: cannot leave
    assert dstate_near(s.dstates, math.radians(260), tol, arriving=True) == 3  # came in through 90
    assert dstate_near(s.dstates, math.radians(135), math.radians(30), arriving=False) is None
    assert dstate_near(s.dstates, None, tol, arriving=False) is None
