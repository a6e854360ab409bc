"""Where the door rule's visits stand and which are one (issue 11, session 14): the
pose of a visit is where its pass came closest to the place, a place only the door
rule makes stands in front of the door, and two door junctions beside each other are
one visit: all with the door rule (SegmentConfig.crossed); without it visits are as before.
Session 15: the door rule in reading only (SegmentConfig.door_places)."""
import math
from typing import NamedTuple

import numpy as np

from perception.angles import angle_diff
from perception.crossed import CrossedConfig, RouteCrossings
from perception.detector import star_from_scans
from perception.doorfront import door_front, door_refiner
from perception.lpm import Pose
from perception.segconfig import SegmentConfig, Visit
from perception.segment import segment_found
from perception.stays import merge_turn_backs, one_place, split_excursions
from tests.perception import synthetic as syn

FRONT = dict(step=0.5, n_beams=181, fov=math.pi)  # a recorded log's front laser, a scan every half metre


class _Rec(NamedTuple):
    pose: Pose


def _records(xs):
    return [_Rec(Pose(float(x), 0.0, 0.0)) for x in xs]


def test_a_visit_stands_where_its_pass_came_closest_to_the_place():
    # a scan a metre apart; the detector saw the place (centre x = 2.2) only at x = 4
    records = _records([0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0])
    one = Visit(4, 4, (2.2, 0.0), None, None, None, True)
    assert one.nearest_record(records) == 2
    assert one._replace(approach=False).nearest_record(records) == 4   # without the door rule: its own records
    # the pass's own records hold the nearest: unchanged
    assert Visit(1, 3, (2.2, 0.0), None, None, None, True).nearest_record(records) == 2
    # the pass comes closer after the visit: its closest record; farther on both sides: the visit's
    assert Visit(3, 3, (6.5, 0.0), None, None, None, True).nearest_record(records) == 6
    assert Visit(3, 3, (3.0, 1.0), None, None, None, True).nearest_record(records) == 3


def test_two_door_junctions_beside_each_other_are_one_visit_only_with_the_door_rule():
    xy = np.array([[x, 0.0] for x in np.arange(0.0, 20.01, 0.5)])
    door = SegmentConfig(crossed=CrossedConfig())
    # cores 1.8 m apart, 2 m of route between: one visit with the door rule, two without
    assert one_place(door, xy, 2, (1.0, 0.0), 6, (2.8, 0.0))
    assert not one_place(SegmentConfig(), xy, 2, (1.0, 0.0), 6, (2.8, 0.0))
    # the same cores with a 10 m loop between them: two visits
    assert not one_place(door, xy, 2, (1.0, 0.0), 22, (2.8, 0.0))
    # 2.5 m apart: two visits
    assert not one_place(door, xy, 2, (1.0, 0.0), 6, (3.5, 0.0))
    # merge_turn_backs with the door rule's test keeps the longer part's core
    raw = [(0, 2, (1.0, 0.0)), (6, 12, (2.8, 0.0)), (30, 31, (15.0, 0.0))]
    joined = merge_turn_backs(raw, 1.5, lambda *ends: one_place(door, xy, *ends))
    assert joined == [(0, 12, (2.8, 0.0)), (30, 31, (15.0, 0.0))]
    assert merge_turn_backs(raw, 1.5) == raw


def test_a_place_only_the_door_makes_stands_in_front_of_the_door():
    """The drive-by star of a door at x = 0 (a plain corridor without the door rule), as if
    its core sat 0.9 m along the corridor: the visit stands in front of the door."""
    world = syn.corridor_with_door()
    by = syn.drive(world, [(-6.0, 0.0), (6.0, 0.0)], **FRONT)
    star = star_from_scans([(r.scan, r.pose) for r in by if abs(r.pose.x) <= 4.0], (0.0, 0.0), 0.0)
    assert star is not None and not star.is_place()
    into_room = RouteCrossings([(-6.0, 0.0), (0.0, 0.0), (0.0, 3.0), (0.0, 0.0), (6.0, 0.0)])
    config = SegmentConfig(crossed=CrossedConfig())
    off = star._replace(center=(0.9, star.center[1]))
    x, y = door_front(off, into_room, config)
    assert abs(x) < 0.25 and abs(y - star.center[1]) < 0.25   # the door's foot on the corridor's axis
    assert door_front(off, RouteCrossings([(-6.0, 0.0), (6.0, 0.0)]), config) is None  # door never crossed
    assert door_front(off, None, config) is None                                       # the rule off


def test_door_places_make_a_place_of_a_stay_in_front_of_a_door_the_route_goes_through():
    """SegmentConfig.door_places (session 15): the detector's stays are read with the doors
    the route crosses; a drive-by stay in front of the room's door is a junction standing in
    front of the door; never when the route does not go through the door, nor with it off."""
    world = syn.corridor_with_door()
    into = syn.drive(world, [(-8.0, 0.0), (0.0, 0.0), (0.0, 3.0), (0.0, 0.0), (8.0, 0.0), (-8.0, 0.0)], **FRONT)
    by = [k for k, r in enumerate(into) if abs(r.pose.theta) > 3.0 and abs(r.pose.x - 0.5) <= 0.3]
    found = [(by[0], by[-1], (0.6, 0.0))]     # the detector's stay, its core 0.6 m along the corridor
    on = segment_found(into, found, SegmentConfig(door_places=True))
    assert len(on.visits) == 1
    visit = on.visits[0]
    assert math.dist(visit.core_xy, (0.0, 0.0)) < 0.3                # in front of the door
    assert sum(d.outward for d in visit.star.dstates) == 3
    assert any(d.outward and angle_diff(d.heading_rad, math.pi / 2) < 0.5 for d in visit.star.dstates)  # into the room
    assert segment_found(into, found, SegmentConfig()).visits == ()   # off: a plain corridor, no visit
    past = syn.drive(world, [(-8.0, 0.0), (8.0, 0.0), (-8.0, 0.0)], **FRONT)
    by = [k for k, r in enumerate(past) if abs(r.pose.theta) > 3.0 and abs(r.pose.x - 0.5) <= 0.3]
    assert segment_found(past, [(by[0], by[-1], (0.6, 0.0))], SegmentConfig(door_places=True)).visits == ()
    assert door_refiner(into, SegmentConfig(door_places=True)) is None   # the detector is the gateway rule's


def test_a_room_the_route_drives_into_from_a_stay_and_turns_back_in_splits_the_stay():
    """SegmentConfig.excursion_m (session 15): the place, the room at the route's farthest
    point, the place again; not a stay the route only drives through, nor a short poke."""
    out = [(0.0, 0.5 * k) for k in range(7)]                        # into a room to (0, 3) and back
    xy = np.array([(-1.0, 0.0), (-0.5, 0.0)] + out + out[-2::-1] + [(0.5, 0.0), (1.0, 0.0)])
    parts = split_excursions((0, len(xy) - 1, (0.0, 0.0)), xy, 2.0)
    assert [p[2] for p in parts] == [(0.0, 0.0), (0.0, 3.0), (0.0, 0.0)]
    assert parts[0][0] == 0 and parts[-1][1] == len(xy) - 1
    assert all(math.dist(xy[i], (0.0, 0.0)) > 1.5 for i in range(parts[1][0], parts[1][1] + 1))
    assert parts[0][1] + 1 == parts[1][0] and parts[1][1] + 1 == parts[2][0]
    through = np.array([(x, 0.0) for x in np.arange(-3.0, 3.01, 0.5)])   # drives on: no return
    assert split_excursions((0, len(through) - 1, (0.0, 0.0)), through, 2.0) == [(0, len(through) - 1, (0.0, 0.0))]
    assert split_excursions((0, len(xy) - 1, (0.0, 0.0)), xy, 3.5) == [(0, len(xy) - 1, (0.0, 0.0))]
