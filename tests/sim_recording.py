"""Record every scan a simulated robot takes, with its odometry pose, as
perception LaserRecords: what a ROS bag recorded on the robot would hold
(``/scan`` and ``/odom``), for tests and benchmarks that replay a simulated run.

:func:`recording` wraps ``sim.robot.Robot._sense`` (the one place a robot
senses after each step) for the duration of a ``with`` block; the simulator
itself is unchanged and runs exactly as without it.
"""
from __future__ import annotations

import contextlib
from typing import Iterator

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
