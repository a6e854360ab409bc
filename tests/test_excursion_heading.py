"""A short travel leg after a false stop's excursion keeps the corridor's
direction (:meth:`bridge.agents.robot.SimRobotAgent._motion_heading`,
``EXCURSION_ASIDE``; issue 13, session 15).

The world is drawn by hand: one straight corridor 20 m long, 2 m wide, a dead
end at each end; the robot starts 1 m from the west end facing east. Its stop
test is made to say two false stops, as session 14 met them on a
comfort-band office under a wide setting (a hall's centre seen from its mouth):
at x = 5 m a place core 3 m ahead on the axis (the robot drives there, reads a
plain corridor, and drives back: an excursion), then, 1.25 m further on, a
stop without a core. The second leg is shorter than the 1.5 m the arrival
heading is measured over, so the pose 1.5 m back from its end lay on the
excursion's way back, ahead of the robot: the heading pointed west and the
robot travelled back to the dead end it came from.
"""
from __future__ import annotations

import math

import pytest

from bridge.agents import robot as robot_module
from bridge.agents.robot import SimRobotAgent
from sim.corridors import network_world
from sim.geometry import Pose

FIRST_STOP_X = 5.0      # m: the false stop with a core ahead
CORE_AHEAD_M = 3.0      # m: that core, ahead on the axis
SECOND_STOP_M = 1.25    # m past the first stop: a stop without a core (a leg under 1.5 m)


class FalseStops(SimRobotAgent):
    """The robot whose stop test also says the two false stops of the module text."""

    said = 0

    def _stop(self, scan, odom) -> bool:
        stop = super()._stop(scan, odom)
        if self.said == 0 and odom.x > FIRST_STOP_X:
            self.said, self.core = 1, (odom.x + CORE_AHEAD_M, odom.y)
            return True
        if self.said == 1 and odom.x > FIRST_STOP_X + SECOND_STOP_M:
            self.said, self.core = 2, None
            return True
        return stop


def _leave_east(monkeypatch, aside: bool):
    monkeypatch.setattr(robot_module, "EXCURSION_ASIDE", aside)
    world = network_world("straight", [(0.0, 0.0), (20.0, 0.0)], [(0, 1)], 2.0, (), Pose(1.0, 0.0, 0.0))
    agent = FalseStops(world, seed=0)
    _, axis = agent.leave(0.0, "midline")
    return agent, axis


@pytest.mark.parametrize("aside", [True, False])
def test_a_short_leg_after_an_excursion(monkeypatch, aside: bool) -> None:
    agent, axis = _leave_east(monkeypatch, aside)
    assert agent.said == 2 and len(agent.detours) == 1     # both false stops were made, one excursion
    x = agent.robot.pose.x
    if aside:
        # the travel goes on east to the far dead end and arrives heading east
        assert x > 18.0 and abs(math.remainder(axis, 2 * math.pi)) < math.radians(20)
    else:
        # session 14's turn-back: the heading from the excursion sends the robot home
        assert x < 3.0 and abs(math.remainder(axis - math.pi, 2 * math.pi)) < math.radians(20)
