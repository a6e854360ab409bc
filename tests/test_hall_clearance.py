"""A hall the path runs straight through is a place only when its core is metres from the
walls (``bridge.agents.seeing.HALL_MIN_CLEARANCE_M``, issue 13, session 16).

Develop ``wild-office:3:17001`` (FRESH15, scored at session 15; in-sample since session 16):
its corridor from true place 0 to true place 1 is 1.3 m wide and widens to about 2.7 m for a
few metres beside an alcove. There the core of a plain corridor (one fragment straight
through) is about twice as far from the walls as its gateways (1.3 m against 0.6-0.7 m), so
the hall rule (``HALL_RATIO``) called it a place: a place in the middle of a corridor that the
robot stopped at on every pass, read the same each time, so that no check before "done"
could doubt it (session 15's merged main: 7 places for 6, unique, said done).
"""
from __future__ import annotations

import math

import pytest

from bridge.agents import seeing
from bridge.agents.robot import SimRobotAgent
from perception.detector import DetectorConfig, is_place
from perception.gateways import Gateway
from perception.star import Star, StarDstate
from sim.geometry import Pose as SimPose
from sim.robot import Robot
from sim.worlds import load

WORLD = "wild-office:3:17001"


def _straight_star(core_m: float, gateway_m: float) -> Star:
    """A plain corridor star (one fragment, both dstates outward) whose core is ``core_m``
    and whose gateways are ``gateway_m`` from the walls."""
    def gw(heading: float) -> Gateway:
        return Gateway((0.0, 0.0), ((0.0, 0.0), (0.0, 0.0)), heading, gateway_m, True, 0, 0)
    dstates = (StarDstate(0.8, "midline", 1, gw(0.8), True, 0),
               StarDstate(0.8 - math.pi, "midline", 0, gw(0.8 - math.pi), True, 0))
    return Star(dstates, (0.0, 0.0), (), core_m)


def test_a_straight_through_core_must_be_metres_from_the_walls() -> None:
    """The rule on a star alone: the phantom's clearances (1.36 m core, 0.7 m gateways) pass
    the hall ratio but not the clearance; a 7 m hall's core (3.5 m) passes both; perception's
    default (0 m) keeps the old rule for log replay."""
    phantom, hall = _straight_star(1.36, 0.7), _straight_star(3.5, 1.0)
    old = DetectorConfig(hall_ratio=1.5)
    assert DetectorConfig().hall_min_clearance_m == 0.0
    assert is_place(phantom, old) and is_place(hall, old)
    new = old._replace(hall_min_clearance_m=2.0)
    assert not is_place(phantom, new) and is_place(hall, new)
    assert seeing.detector_config().hall_min_clearance_m == seeing.HALL_MIN_CLEARANCE_M >= 2.0
    assert seeing.star_config().hall_min_clearance_m == seeing.HALL_MIN_CLEARANCE_M


def _leave_place_0_towards_place_1():
    """Drive from true place 0 along its dstate whose segment leads to true place 1, by
    midline, as SimRobotAgent.leave does; the world and the agent where the travel ended."""
    world = load(WORLD)
    seg = next(s for s in world.truth.segments if {s[0], s[2]} == {0, 1})
    dstate = seg[1] if seg[0] == 0 else seg[3]
    p = world.truth.places[0]
    heading = p.star[dstate].heading
    agent = SimRobotAgent(world, 0)
    agent.robot = Robot(world, pose=SimPose(p.x, p.y, heading), seed=0)
    agent.leave(heading, "midline")
    return world, agent


@pytest.mark.slow
@pytest.mark.parametrize("clearance, ends_at", [(None, 1), (0.0, None)])
def test_a_corridor_widened_by_an_alcove_is_no_place(monkeypatch, clearance, ends_at) -> None:
    """With the rule the travel from place 0 goes past the widening to true place 1, a place
    (its laws are not compared: with the wide settings off, a wide corridor there reads ``none``);
    with the rule off (0 m) it stops at the widening, no true place within 2 m, and reads a
    plain corridor there whose core is under 2 m from the walls. (About 20 s each.)"""
    if clearance is not None:
        monkeypatch.setattr(seeing, "HALL_MIN_CLEARANCE_M", clearance)
    world, agent = _leave_place_0_towards_place_1()
    pose = agent.robot.pose
    assert world.truth.place_at(pose.x, pose.y, radius=2.0) == ends_at
    if ends_at is None:
        assert agent.star.is_plain_corridor() and agent.star.core_clearance_m < 2.0
    else:
        assert agent.star.is_place() and not agent.star.is_plain_corridor()
