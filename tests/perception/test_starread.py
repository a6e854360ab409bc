"""perception.segconfig.StarRead: the same star on every pass through a place (issue 11).

A T junction with a door opposite its stem (a corridor beyond it), driven by
with a front laser, then driven through the door and back: with the gateway
rule alone the drive-by pass reads a T (the stem ends at the place, the door
is too narrow for a fragment) and the passes through the door a crossing (the
robot's own motion makes the stem go through); with the doors the route crosses
(``crossed_doors``) or every pass's motion (``route_passes_m``) read into every
visit's star, both passes read the crossing, and the visits are the same ones.
"""
import math

import numpy as np

from perception.segconfig import SegmentConfig, StarRead
from perception.segment import segment_run
from perception.stays import pass_ends
from tests.perception import synthetic as syn

FRONT = dict(step=0.5, n_beams=181, fov=math.pi)  # a recorded log's front laser, a scan every half metre
T_WITH_DOOR = syn.World([(-10, -1, 10, 1), (-1, -10, 1, 1), (-0.45, 0.9, 0.45, 1.25), (-1, 1.25, 1, 10)])
ROUTE = [(-9.0, 0.0), (9.0, 0.0), (0.0, 0.0), (0.0, 9.0), (0.0, 0.0), (0.0, -9.0)]


def _at_t(seg):
    return [v for v in seg.visits if math.dist(v.core_xy, (0.0, 0.0)) < 1.0]


def _shape(star):
    """A star's shape up to rotation: the cyclic sequence of outward flags."""
    flags = tuple(d.outward for d in star.dstates)
    return min(flags[k:] + flags[:k] for k in range(len(flags)))


def test_pass_ends_are_the_runs_of_poses_near_a_point():
    xy = np.array([(-3, 0), (-0.5, 0), (0.5, 0), (3, 0), (0.2, 0), (-3, 0)], dtype=float)
    assert pass_ends(xy, (0.0, 0.0), 1.0) == [(1, 2), (4, 4)]
    assert pass_ends(xy, (10.0, 0.0), 1.0) == []


def test_one_star_on_every_pass_with_the_route_read_in():
    records = syn.drive(T_WITH_DOOR, ROUTE, **FRONT)
    off = segment_run(records, SegmentConfig())
    spans = [(v.first, v.last) for v in off.visits]
    at_t = _at_t(off)
    assert len(at_t) == 3
    assert _shape(at_t[0].star) == (False, True, True, True)  # the drive-by: a T
    assert {_shape(v.star) for v in at_t[1:]} == {(True, True, True, True)}  # through the door: a crossing
    for read in (StarRead(crossed_doors=True), StarRead(route_passes_m=1.0)):
        on = segment_run(records, SegmentConfig(star_read=read))
        assert [(v.first, v.last) for v in on.visits] == spans  # the same visits
        shapes = {_shape(v.star) for v in _at_t(on)}
        assert shapes == {(True, True, True, True)}, read     # a crossing on every pass
        assert len(on.travels) == len(on.visits) - 1
