"""Record every scan a simulated robot takes, with its odometry pose, as
perception LaserRecords: what a ROS bag recorded on the robot would hold
(``/scan`` and ``/odom``), for tests and benchmarks that replay a simulated run.

:func:`recording` wraps ``sim.robot.Robot._sense`` (the one place a robot
senses after each step) for the duration of a ``with`` block; the simulator
itself is unchanged and runs exactly as without it.
"""
from __future__ import annotations

import contextlib
from typing import Callable, Iterator

from perception.carmen import LaserRecord
from perception.lpm import Pose, make_scan
from sim.robot import Robot


@contextlib.contextmanager
def recording() -> Iterator[list[LaserRecord]]:
    """Inside the block, every robot's scans and odometry poses go to the list yielded."""
    records: list[LaserRecord] = []
    sense = Robot._sense

    def recorded(self, before):
        scan = sense(self, before)
        o = self.odom
        pose = Pose(float(o.x), float(o.y), float(o.theta))
        records.append(LaserRecord(make_scan(scan.ranges, scan.angles, scan.max_range), pose, pose,
                                   float(scan.stamp)))
        return scan

    Robot._sense = recorded
    try:
        yield records
    finally:
        Robot._sense = sense


def straight_scans(robot: Robot, keep_going: Callable[[Robot], bool], speed: float = 0.5):
    """Drive ``robot`` straight ahead at ``speed`` m/s while ``keep_going(robot)``:
    the (perception Scan, odometry Pose) of every step, and the last odometry position."""
    scans = []
    while keep_going(robot):
        robot.step(speed, 0.0)
        s, o = robot.scan, robot.odom
        scans.append((make_scan(s.ranges, s.angles, s.max_range), Pose(o.x, o.y, o.theta)))
    return scans, (robot.odom.x, robot.odom.y)
