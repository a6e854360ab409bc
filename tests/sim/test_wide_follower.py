"""The law follower's wide fallback (issue 13, session 10): walls the robot band
finds beyond the narrow band are followed only as a wide corridor's parallel pair,
never one alone (a single far wall pulled the robot off comfort-band routes)."""
from __future__ import annotations

import math

from sim.control import LawFollower, wide_pair
from sim.corridors import network_world
from sim.geometry import Pose
from sim.robot import Robot
from sim.scanview import Wall


def _walls(width: float, y: float):
    """The wide follower's walls in a straight corridor ``width`` m wide, the
    robot ``y`` m left of its axis, heading along it."""
    world = network_world("w", [(0.0, 0.0), (30.0, 0.0)], [(0, 1)], widths=width)
    robot = Robot(world, Pose(10.0, y, 0.0), seed=0)
    return LawFollower("midline", wide=True)._walls(robot.scan)


def test_a_four_metre_corridor_gives_both_walls_to_centre_between() -> None:
    left, right, reach = _walls(4.0, 0.0)          # walls 2.0 m away: beyond the narrow band
    assert left is not None and right is not None
    assert abs(left.distance - 2.0) < 0.1 and abs(right.distance - 2.0) < 0.1
    assert reach == (2.5, 2.5)


def test_off_the_axis_of_a_wide_corridor_the_far_wall_pairs_with_the_near_one() -> None:
    left, right, _ = _walls(4.0, 0.6)              # near wall 1.4 m (narrow), far 2.6 m (wide)
    assert left is not None and right is not None and right.distance > 2.3


def test_a_single_far_wall_is_not_followed() -> None:
    # a 6.4 m passage, the robot 0.6 m left of its axis: the left wall 2.6 m away
    # (within the robot band), the right one 3.8 m (beyond it): one wall only
    left, right, reach = _walls(6.4, 0.6)
    assert (left, right) == (None, None) and reach == (1.5, 1.5)


def test_wide_pair_needs_two_parallel_walls() -> None:
    assert wide_pair(Wall(2.0, 0.02), Wall(2.1, -0.03))
    assert not wide_pair(Wall(2.0, 0.0), None)
    assert not wide_pair(Wall(2.0, 0.0), Wall(2.0, math.radians(20)))
