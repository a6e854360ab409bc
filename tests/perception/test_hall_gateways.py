"""A corridor mouth beyond a sharp-turn node: the centre of a hall is still a place.

In ``random-office:3:11`` a robot coming down the north corridor into the
south-east hall sees a skeleton that bends on its way from the hall's centre
to the corridor mouths; ``find_place_cores`` inserts turn nodes there, and
before ``perception.gateways._through_turns`` the junction at the centre had
no gateway at all (no place: the robot ran on to the hall's far wall and
dropped out of the team run).
"""
from __future__ import annotations

import math

from bridge.agents.robot import star_config
from perception.detector import star_from_scans
from sim.geometry import Pose as SimPose
from sim.robot import Robot
from sim.worlds import load
from tests.sim_recording import straight_scans


def _approach_scans():
    world = load("random-office:3:11")
    robot = Robot(world, pose=SimPose(23.1, 8.0, -math.pi / 2), seed=0)
    return straight_scans(robot, lambda r: r.odom.y > 0.3)


def test_hall_centre_reached_from_a_corridor_is_a_place() -> None:
    scans, here = _approach_scans()
    star = star_from_scans(scans, here, None, star_config())
    assert star is not None and star.is_place()
    travelable = [d for d in star.dstates if d.outward and d.law in ("midline", "leftwall", "rightwall")]
    assert len(travelable) >= 2          # the corridor it came down and the one going west
