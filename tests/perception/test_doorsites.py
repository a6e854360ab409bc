"""One reading of a door junction on every pass (issue 11, session 16;
SegmentConfig.door_sites, perception.doorsites): a pass that drives by a door junction
the door_places reading made a place of is a visit there too, and every visit of the
junction has one star; off, the door_places reading's visits are as before."""
import math

import numpy as np

from perception.angles import angle_diff
from perception.doorsites import DOOR_SITE_M, drive_bys, sites_of
from perception.segconfig import SegmentConfig
from perception.segment import segment_found
from tests.perception import synthetic as syn

FRONT = dict(step=0.5, n_beams=181, fov=math.pi)  # a recorded log's front laser, a scan every half metre


def test_door_fronts_within_door_join_m_are_one_site_at_their_mean():
    sites = sites_of([(0.0, 0.0), (0.4, 0.2), (5.0, 0.0), (0.2, -0.2), (6.9, 0.0)], 2.0)
    assert len(sites) == 2                       # (6.9, 0) is 1.9 m from the second site's first front
    assert math.dist(sites[0], (0.2, 0.0)) < 1e-9 and math.dist(sites[1], (5.95, 0.0)) < 1e-9
    assert len(sites_of([(0.0, 0.0), (2.5, 0.0)], 2.0)) == 2
    assert sites_of([], 2.0) == []


def test_a_drive_by_is_a_pass_near_the_site_that_no_visit_holds():
    xy = np.array([(x, 0.0) for x in np.arange(-5.0, 5.01, 0.5)] + [(x, 0.0) for x in np.arange(5.0, -5.01, -0.5)])
    passes = drive_bys(xy, (0.0, 0.0), [])
    assert len(passes) == 2 and all(math.dist(xy[i], (0.0, 0.0)) <= DOOR_SITE_M for a, b in passes for i in (a, b))
    held = [(passes[0][0], passes[0][1], (0.0, 0.0), None)]
    assert drive_bys(xy, (0.0, 0.0), held) == [passes[1]]          # the pass with a stay is not a drive-by
    assert drive_bys(xy, (0.0, 3.0), []) == []                      # a site the route never comes near


def test_every_pass_by_a_crossed_door_is_one_visit_with_one_star():
    """The route goes into the room and out, drives by westbound (the detector's one stay at
    the door, 0.6 m along the corridor) and eastbound again, turning back at the corridor's
    two dead ends (stays too). door_places alone: one visit at the door; door_sites: the room
    trip and the eastbound drive-by are visits there too, all three in front of the door with
    one star that has the room's fragment; every travel tied at both ends."""
    world = syn.corridor_with_door()
    route = [(-8.0, 0.0), (0.0, 0.0), (0.0, 3.0), (0.0, 0.0), (8.0, 0.0), (-8.0, 0.0), (8.0, 0.0)]
    records = syn.drive(world, route, **FRONT)
    west = [k for k, r in enumerate(records) if abs(r.pose.theta) > 3.0 and abs(r.pose.x - 0.5) <= 0.3]
    ends = [k for k, r in enumerate(records) if abs(r.pose.x) >= 7.0]
    runs = np.split(np.array(ends), np.flatnonzero(np.diff(ends) > 1) + 1)
    found = sorted([(west[0], west[-1], (0.6, 0.0))]
                   + [(int(r[0]), int(r[-1]), (math.copysign(8.5, records[r[0]].pose.x), 0.0)) for r in runs])
    alone = segment_found(records, found, SegmentConfig(door_places=True))
    at_door = [v for v in alone.visits if abs(v.core_xy[0]) < 2.0]
    assert len(at_door) == 1
    seg = segment_found(records, found, SegmentConfig(door_sites=True))
    door = [v for v in seg.visits if abs(v.core_xy[0]) < 2.0]
    assert len(door) == 3
    assert [v.first for v in seg.visits] == sorted(v.first for v in seg.visits)
    assert door[1].first == west[0]                                         # the detector's stay in the middle
    assert len({v.star for v in door}) == 1                                 # one star for every pass
    star = door[0].star
    assert sum(d.outward for d in star.dstates) == 3
    assert any(d.outward and angle_diff(d.heading_rad, math.pi / 2) < 0.5 for d in star.dstates)  # into the room
    assert all(math.dist(v.core_xy, (0.0, 0.0)) < 0.4 for v in door)
    assert len(seg.travels) == len(seg.visits) - 1
    assert all(t.leave_dstate is not None and t.arrive_dstate is not None for t in seg.travels)
    off = segment_found(records, found, SegmentConfig())
    assert not any(abs(v.core_xy[0]) < 2.0 for v in off.visits)             # every door reading off: no place
