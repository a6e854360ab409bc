"""Control laws on the robot's own sensing: staying in the corridor, the law
rule from a scan, and travel from place to place."""
import math

import numpy as np
import pytest

from perception.angles import TAU, angle_diff, wrap_angle
from sim.control import LEAVE_DISTANCE, travel, turn_to
from sim.geometry import Pose, point_segment_distance
from sim.laws import TRAVEL_LAWS, law_rule
from sim.placecue import PlaceCue
from sim.robot import Robot
from sim.scanview import fit_walls, scan_law
from sim.worlds import load, network_world, side_room
from tests.sim.tours import ACES_TOUR, ACES_TOUR_PLACES


def corridor_world():
    """A straight 2 m corridor 40 m long, with a door recess, an alcove and an
    open office door along it."""
    extras = side_room(8.0, 0.0, "x", +1, 1.0, 0.9, 0.15)
    extras += side_room(14.0, 0.0, "x", -1, 1.0, 1.0, 0.6)
    extras += side_room(20.0, 0.0, "x", +1, 1.0, 0.9, 0.6, room=(3.0, 3.0))
    return network_world("corridor", [(0.0, 0.0), (40.0, 0.0)], [(0, 1)], 2.0, extras, Pose(0.0, 0.0, 0.0))


def _lateral(robot):
    return np.array([p.y for p in robot.trajectory])


def test_law_rule():
    assert law_rule(True, True, False) == "midline"
    assert law_rule(True, False, False) == "leftwall"
    assert law_rule(False, True, False) == "rightwall"
    assert law_rule(False, False, False) == "none"
    assert law_rule(True, True, True) == "deadend"


@pytest.mark.parametrize("law,start_y,expect_y", [("midline", 0.45, 0.0), ("leftwall", 0.3, 0.3),
                                                  ("rightwall", -0.4, -0.4)])
def test_each_law_keeps_the_robot_in_its_corridor(law, start_y, expect_y):
    world = corridor_world()
    robot = Robot(world, Pose(1.0, start_y, math.radians(8)), seed=1)
    res = travel(robot, law, axis=0.0)
    walls = world.walls
    clear = point_segment_distance(np.array([p[:2] for p in robot.trajectory]), walls)
    assert clear.min() >= robot.radius + 0.1                   # never near a wall
    ys = _lateral(robot)
    xs = np.array([p.x for p in robot.trajectory])
    settled = ys[xs > 8.0]
    assert np.all(np.abs(settled - expect_y) < 0.2), (law, settled.min(), settled.max())
    # the doors, alcove and open office door are not places: it runs to the dead end
    assert res.reason == "stop" and robot.pose.x > 38.0


def test_wall_fit_sees_the_corridor():
    world = corridor_world()
    robot = Robot(world, Pose(5.0, 0.3, math.radians(10)), seed=0)
    walls = fit_walls(robot.scan)
    assert walls.left.distance == pytest.approx(0.7, abs=0.05)
    assert walls.right.distance == pytest.approx(1.3, abs=0.05)
    assert walls.left.angle == pytest.approx(-math.radians(10), abs=0.02)
    assert walls.right.angle == pytest.approx(-math.radians(10), abs=0.02)


@pytest.mark.parametrize("name", ["aces", "tmaze", "random-office:3:0"])
def test_scan_law_at_each_true_place_is_the_true_law(name):
    world = load(name)
    for place in world.truth.places:
        robot = Robot(world, Pose(place.x, place.y, 0.3), seed=0)
        for d in place.star:
            assert scan_law(robot.scan, d.heading - 0.3) == d.law, (name, place.id, d)


def scan_star(scan, odom: Pose, axis: float, directions: int = 4) -> tuple[tuple[float, str, int], ...]:
    """The small-scale star a scan shows at a place of a world whose paths meet at right
    angles, from :func:`scan_law` alone (the test's stand-in for perception's detector): for
    each of ``directions`` evenly spaced directions from the corridor ``axis`` (odometry
    frame), its law; a fragment (a direction and its opposite) is in the star when either
    direction is travelable. ``(heading, law, reverse)`` triples, heading in [0, 2 pi),
    clockwise like the ground truth (Beeson et al. 2005, section 4.3)."""
    step = TAU / directions
    heads = [float((axis + k * step) % TAU) for k in range(directions)]
    laws = [scan_law(scan, float(wrap_angle(h - odom.theta))) for h in heads]
    half = directions // 2
    keep = [k for k in range(directions)
            if laws[k] in TRAVEL_LAWS or laws[(k + half) % directions] in TRAVEL_LAWS]
    order = sorted(keep, key=lambda k: -heads[k])
    pos = {k: i for i, k in enumerate(order)}
    return tuple((heads[k], laws[k], pos[(k + half) % directions]) for k in order)


@pytest.mark.parametrize("name", ["aces", "aliased-office", "random-office:4:1"])
def test_scan_star_at_each_true_place_is_the_true_star(name):
    world = load(name)
    for place in world.truth.places:
        robot = Robot(world, Pose(place.x + 0.1, place.y - 0.1, 0.4), seed=0)
        # in a world frame odometry (the robot starts here), axis 0 = world x
        star = scan_star(robot.scan, robot.odom, 0.02)
        assert [law for _, law, _ in star] == [d.law for d in place.star], (name, place.id)
        assert [rev for _, _, rev in star] == [d.reverse for d in place.star]
        assert all(angle_diff(h, d.heading) < 0.05 for (h, _, _), d in zip(star, place.star))


def _nearest(world, pose):
    return min((math.hypot(p.x - pose.x, p.y - pose.y), p.id) for p in world.truth.places)


def _tour(world, turns, robot=None):
    robot = robot or Robot(world, seed=0)
    axis = robot.odom.theta
    seen = [_nearest(world, robot.pose)]
    for k in turns:
        target = axis + k * math.pi / 2
        law = scan_law(robot.scan, target - robot.odom.theta)
        assert law in TRAVEL_LAWS
        turn_to(robot, target)
        res = travel(robot, law, axis=target)
        assert res.reason == "stop"
        axis = res.axis
        seen.append(_nearest(world, robot.pose))
    return robot, seen


def test_aces_travels_place_to_place_past_doors_alcoves_and_cubicles():
    world = load("aces")
    # north hallway (alcoves, a door): 0 -> 1 -> 2; then down the east hallway
    robot, seen = _tour(world, [0, 0, -1])
    assert [pid for _, pid in seen] == [0, 1, 2, 5]
    assert max(d for d, _ in seen) < 0.5
    # the south hallway with its cubicle openings: 6 -> 7, and the centre atrium
    robot = Robot(world, Pose(-20.0, -20.0, 0.0), seed=3)
    robot, seen = _tour(world, [0, 1], robot)
    assert [pid for _, pid in seen] == [6, 7, 4]
    assert max(d for d, _ in seen) < 0.5


def test_dead_ends_and_u_turns_in_the_tmaze():
    world = load("tmaze")
    robot, seen = _tour(world, [0, -1, 2, 0])
    assert [pid for _, pid in seen] == [0, 1, 3, 1, 2]
    assert max(d for d, _ in seen) < 0.5


def test_random_office_walk_follows_true_segments():
    world = load("random-office:3:0")
    adjacent = {(a, b) for a, _, b, _ in world.truth.segments}
    adjacent |= {(b, a) for a, b in adjacent}
    robot = Robot(world, seed=0)
    rng = np.random.default_rng(0)
    axis = robot.odom.theta
    prev = _nearest(world, robot.pose)[1]
    for _ in range(6):
        options = [(k, scan_law(robot.scan, axis + k * math.pi / 2 - robot.odom.theta)) for k in (0, -1, 1, 2)]
        options = [(k, law) for k, law in options if law in TRAVEL_LAWS]
        k, law = options[int(rng.integers(len(options)))]
        turn_to(robot, axis + k * math.pi / 2)
        res = travel(robot, law, axis=axis + k * math.pi / 2)
        axis = res.axis
        d, pid = _nearest(world, robot.pose)
        assert d < 1.0 and (prev, pid) in adjacent
        prev = pid


def test_custom_stop_test_is_asked_only_after_leaving():
    world = corridor_world()
    robot = Robot(world, seed=0)
    calls = []

    def stop(scan, odom):
        calls.append(odom.x)
        return True                                   # "in a place" all the time

    res = travel(robot, "midline", stop, axis=0.0)
    # always True: never answered False after leaving, so it runs to the blocked end
    assert res.reason == "blocked" and len(calls) > 10
    robot = Robot(world, seed=0)
    res = travel(robot, "midline", lambda scan, odom: odom.x > 5.0, axis=0.0)
    assert res.reason == "stop" and 5.0 < robot.odom.x < 5.3
    assert res.distance >= LEAVE_DISTANCE


def test_turn_to_reaches_the_heading():
    robot = Robot(corridor_world(), Pose(3.0, 0.0, 0.0), seed=0)
    turn_to(robot, math.pi / 2)
    assert angle_diff(robot.odom.theta, math.pi / 2) < 0.02


def test_place_cue_ignores_doors_but_sees_junctions():
    world = load("aces")
    cue = PlaceCue()
    # abreast of the alcove at x=-12 and the door at x=13 on the north hallway: no place
    for x in (-12.0, 13.0, 8.0):
        robot = Robot(world, Pose(x, 20.0, 0.0), seed=0)
        assert not cue(robot.scan, robot.odom)
    robot = Robot(world, Pose(0.05, 20.0, 0.0), seed=0)     # just past the middle of the T junction
    assert cue(robot.scan, robot.odom)


@pytest.mark.slow
def test_aces_full_tour():
    world = load("aces")
    robot, seen = _tour(world, ACES_TOUR)
    assert tuple(pid for _, pid in seen) == ACES_TOUR_PLACES
    assert max(d for d, _ in seen) < 0.5
