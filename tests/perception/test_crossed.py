"""perception.crossed: a door the route crosses opens a fragment on every pass (issue 11)."""
import math

from perception.angles import angle_diff
from perception.crossed import CrossedConfig, RouteCrossings, crossed_doors, with_crossed_doors
from perception.detector import star_from_scans
from perception.segconfig import SegmentConfig
from perception.segment import segment_run
from tests.perception import synthetic as syn

FRONT = dict(step=0.5, n_beams=181, fov=math.pi)  # a recorded log's front laser, a scan every half metre


def test_route_crosses_a_line_only_where_it_goes_through():
    route = RouteCrossings([(0.0, 0.0), (0.0, 3.0), (0.0, 0.0), (-6.0, 0.0)])
    assert route.crosses((-0.4, 1.0), (0.4, 1.0))          # the door it went through
    assert not route.crosses((2.6, 1.0), (3.4, 1.0))       # a door beside it
    assert not route.crosses((-0.4, 3.5), (0.4, 3.5))      # beyond where it turned back
    assert route.crosses((-3.0, -0.5), (-3.0, 0.5))        # the corridor it drove along
    assert not RouteCrossings([(1.0, 1.0)]).crosses((0.0, 0.0), (2.0, 2.0))  # one pose: no segment


def _drive_by_star():
    """The star at a door junction read from a front laser driving past the door."""
    world = syn.corridor_with_door()
    by = syn.drive(world, [(-6.0, 0.0), (6.0, 0.0)], **FRONT)
    return star_from_scans([(r.scan, r.pose) for r in by if abs(r.pose.x) <= 4.0], (0.0, 0.0), 0.0)


def test_a_door_the_route_never_crosses_stays_no_fragment():
    star = _drive_by_star()
    assert star is not None and not star.is_place()        # the gateway rule: a plain corridor
    assert any(not g.opens_fragment for g in star.gateways)  # the door's gateway is there
    corridor_only = RouteCrossings([(-6.0, 0.0), (6.0, 0.0)])
    assert crossed_doors(star, corridor_only) == []
    assert with_crossed_doors(star, corridor_only) == star
    assert with_crossed_doors(star, None) == star


def test_a_door_the_route_crosses_elsewhere_in_the_log_opens_an_ending_fragment():
    star = _drive_by_star()
    into_room = RouteCrossings([(0.0, 0.0), (0.0, 3.0), (0.0, 0.0)])  # another pass, through the door
    (door,) = crossed_doors(star, into_room)
    new = with_crossed_doors(star, into_room)
    assert new.is_place() and len(new.dstates) == 4 and new.num_fragments == 2
    out = [d for d in new.dstates if d.gateway == door]
    assert {d.outward for d in out} == {True, False}       # a fragment ending at the place
    assert angle_diff(next(d.heading_rad for d in out if d.outward), math.pi / 2) < math.radians(35)
    # a door narrower than the robot can drive through is never a crossed door
    assert crossed_doors(star, into_room, CrossedConfig(min_opening_m=1.0)) == []


def test_every_pass_by_a_door_the_robot_once_went_through_is_a_visit_with_one_star():
    """Drive past the door to the corridor's east end, back, into the room and out, to
    the west end: with the rule both passes at the door are visits with the same star
    (up to the door's heading); with the gateway rule alone neither pass is a visit."""
    world = syn.corridor_with_door()
    route = [(-6.0, 0.0), (9.3, 0.0), (0.0, 0.0), (0.0, 3.0), (0.0, 0.0), (-9.3, 0.0)]
    records = syn.drive(world, route, **FRONT)
    off = segment_run(records, SegmentConfig())
    on = segment_run(records, SegmentConfig(crossed=CrossedConfig()))
    at_door = [v for v in on.visits if math.dist(v.core_xy, (0.0, 0.0)) < 1.0]
    assert not [v for v in off.visits if math.dist(v.core_xy, (0.0, 0.0)) < 1.0]
    assert len(on.visits) == len(off.visits) + 2 and len(at_door) == 2
    assert at_door[0].last < 40 < at_door[1].first          # the drive-by pass, then the pass into the room
    for v in at_door:
        assert len(v.star.dstates) == 4 and v.star.num_fragments == 2
        assert sum(not d.outward for d in v.star.dstates) == 1
    assert len(on.travels) == len(on.visits) - 1


def test_a_crossed_door_opposite_a_branch_makes_the_branch_go_through():
    """A T junction with a door opposite its stem: the stem's fragment, read as ending at
    the place, goes on through the door when the route crosses it (a crossing, 2 through
    fragments), instead of a second fragment pointing almost where the stem's inward dstate does."""
    world = syn.World([(-10, -1, 10, 1), (-1, -10, 1, 1), (-0.45, 0.9, 0.45, 1.25), (-2, 1.25, 2, 5.25)])
    by = syn.drive(world, [(-6.0, 0.0), (6.0, 0.0)], **FRONT)
    star = star_from_scans([(r.scan, r.pose) for r in by if abs(r.pose.x) <= 4.0], (0.0, 0.0), 0.0)
    assert star is not None and len(star.dstates) == 4 and sum(not d.outward for d in star.dstates) == 1
    new = with_crossed_doors(star, RouteCrossings([(0.0, 0.0), (0.0, 3.0)]))
    assert len(new.dstates) == 4 and new.num_fragments == 2 and all(d.outward for d in new.dstates)
