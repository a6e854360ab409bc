"""Control laws and the travel behaviour, on the robot's own sensing only.

Everything here reads the robot's scan (:attr:`Robot.scan`) and odometry
(:attr:`Robot.odom`), never the world or the true pose.

Trajectory-following laws (names as in the facts, SPEC section 1):

- ``midline``: keep to the centre between the left and right walls;
- ``leftwall`` / ``rightwall``: keep the distance to the wall on that side
  (the distance found when the travel starts, clamped to 0.5..1.2 m).

Each step the walls beside the robot are fitted robustly
(:func:`sim.scanview.fit_walls`); their direction gives the
corridor axis in the odometry frame, low-pass filtered and held while no wall
is seen. A law whose wall is missing falls back to the wall that is there,
and to holding the axis in open space.

``travel(robot, law, stop)`` follows a law until the robot enters the next
place neighbourhood: until ``stop(scan, odom)`` says so, counted only after the
robot has left the start neighbourhood (``LEAVE_DISTANCE`` m of travel, and
``stop`` has answered False over a run of ``CLEAR_RUN`` m). The default stop test is
:class:`sim.placecue.PlaceCue`, a scan-only detector of junctions, dead ends
and open halls. The law of a fragment seen in a scan is
:func:`sim.scanview.scan_law`, by the same rule (:func:`sim.laws.law_rule`)
the ground truth uses.

``python -m sim.control [WORLD]`` travels once from the start pose and prints
where the robot stopped.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass
from typing import Callable, NamedTuple

import numpy as np

from perception.angles import wrap_angle
from perception.lawband import LAW_WALL_M

from .geometry import Pose
from .laws import ROBOT_BAND, TRAVEL_LAWS
from .lidar import Scan
from .placecue import PlaceCue
from .robot import Robot
from .scanview import Wall, fit_walls, fit_walls_wide, free_ahead, scan_law
from .worlds import load

#: Travels follow walls up to the robot band (:meth:`LawFollower._walls`): with the
#: wild-office perception settings ``bridge.agents.seeing.WIDE`` (scored on held-out in
#: sessions 8 and 9, each time lowering the random offices, so off until session 15, which
#: turned it on with ``WIDE``'s setting F).
WIDE_LAWS = False  # off again since session 15's end with bridge.agents.seeing.WIDE (see there)
#: Radians: two walls bound one corridor only when this close to parallel (the
#: heading filter of :meth:`LawFollower.command`, and :func:`wide_pair` for walls
#: the robot band found).
PARALLEL_WALLS_RAD = 0.1
#: Odometric distance a travel covers before its stop test may end it ...
LEAVE_DISTANCE = 1.0
#: ... and a run of this many metres on which the stop test said "no place".
CLEAR_RUN = 0.5

StopTest = Callable[[Scan, Pose], bool]


class TravelResult(NamedTuple):
    reason: str          # "stop": entered a place neighbourhood; "blocked"; "timeout"
    distance: float      # odometric distance travelled, m
    steps: int
    axis: float          # corridor axis at the end, odometry frame, rad
    start_index: int     # trajectory indices of the travel
    end_index: int


@dataclass
class LawFollower:
    """One trajectory-following law, as a step-by-step controller."""

    law: str
    speed: float = 0.6
    axis: float | None = None              # corridor axis, odometry frame
    target: float | None = None            # wall distance kept by leftwall/rightwall
    half_width: float = 1.0                # corridor half-width, remembered
    gain_lateral: float = 1.2
    gain_heading: float = 2.5
    smoothing: float = 0.2
    max_axis_change: float = 0.35
    wide: bool = False                     # follow walls up to the robot band (2.5 m), not 1.5 m only

    def __post_init__(self):
        if self.law not in TRAVEL_LAWS:
            raise ValueError(f"not a travel law: {self.law!r} (one of {', '.join(TRAVEL_LAWS)})")

    def command(self, scan: Scan, odom: Pose) -> tuple[float, float]:
        left, right, reach = self._walls(scan)
        if self.axis is None:
            self.axis = odom.theta
        # corridor direction seen from the walls (the walls' angles are relative to the
        # heading); only straight walls close to the held axis count, parallel if two
        seen = [w.angle for w, r in zip((left, right), reach) if w is not None and w.distance < r]
        if len(seen) == 2 and abs(seen[0] - seen[1]) > PARALLEL_WALLS_RAD:
            seen = []
        if seen:
            est = odom.theta + float(np.mean(seen))
            if abs(wrap_angle(est - self.axis)) < self.max_axis_change:
                self.axis = float(wrap_angle(self.axis + self.smoothing * wrap_angle(est - self.axis)))
        if left is not None and right is not None:
            self.half_width = 0.5 * (left.distance + right.distance)
        if self.target is None and self.law != "midline":
            w = left if self.law == "leftwall" else right
            self.target = float(np.clip(w.distance if w is not None else 0.8, 0.5, 1.2))
        offset = self._offset(left, right)     # where to go, metres to the left
        desired = self.axis + float(np.clip(math.atan(self.gain_lateral * offset), -0.6, 0.6))
        err = float(wrap_angle(desired - odom.theta))
        omega = self.gain_heading * err
        front = free_ahead(scan)
        v = min(self.speed, 0.6 * max(front - 0.4, 0.0)) * max(0.0, math.cos(err)) ** 2
        return v, omega

    def _walls(self, scan: Scan) -> tuple[Wall | None, Wall | None, tuple[float, float]]:
        """The walls the law follows, and per side how far a wall may be to give
        the corridor's direction: the narrow band's (walls within LAW_WALL_M +
        0.3 m, direction from those within LAW_WALL_M, as always) and, on a side
        where it sees none, the robot band's (:data:`sim.laws.ROBOT_BAND`, 2.5 m:
        a corridor wider than about 3.5 m, or a robot off the axis of a 3-4 m one),
        only when that gives a wall on each side, parallel (:func:`wide_pair`)."""
        narrow = [w if w is not None and w.distance < LAW_WALL_M + 0.3 else None for w in fit_walls(scan)]
        if not self.wide or None not in narrow:
            return narrow[0], narrow[1], (LAW_WALL_M, LAW_WALL_M)
        # fit_walls_wide keeps each side the narrow fit found (so a side kept above is
        # the same wall here) and fits the others up to the robot band
        walls = [w if w is not None and w.distance < ROBOT_BAND.wall_m + 0.3 else None
                 for w in fit_walls_wide(scan)]
        if not wide_pair(walls[0], walls[1]):
            return narrow[0], narrow[1], (LAW_WALL_M, LAW_WALL_M)
        reach = tuple(LAW_WALL_M if n is not None else ROBOT_BAND.wall_m for n in narrow)
        return walls[0], walls[1], reach  # type: ignore[return-value]

    def _offset(self, left: Wall | None, right: Wall | None) -> float:
        if self.law == "leftwall" and left is not None:
            return left.distance - self.target
        if self.law == "rightwall" and right is not None:
            return self.target - right.distance
        if left is not None and right is not None:
            return 0.5 * (left.distance - right.distance)
        want = self.target if self.target is not None else self.half_width
        if left is not None:
            return left.distance - want
        if right is not None:
            return want - right.distance
        return 0.0


def wide_pair(left: Wall | None, right: Wall | None) -> bool:
    """Whether walls the robot band found are a wide corridor's two walls: one on
    each side, parallel within :data:`PARALLEL_WALLS_RAD`. A single wall beyond the
    narrow band (a 7 m hall's side crossed off its centre, the far side of an
    opening) is no corridor to centre in: following it pulled the robot off a
    comfort-band route (develop ``random-office:6:3002``, session 10)."""
    return (left is not None and right is not None
            and abs(wrap_angle(left.angle - right.angle)) <= PARALLEL_WALLS_RAD)


def turn_to(robot, heading: float, tol: float = 0.02, gain: float = 3.0, max_steps: int = 200) -> int:
    """Turn in place until the odometry heading is within ``tol`` of ``heading``;
    returns the steps taken."""
    for k in range(max_steps):
        err = float(wrap_angle(heading - robot.odom.theta))
        if abs(err) < tol:
            return k
        omega = float(np.clip(gain * err, -1.5, 1.5))
        if abs(omega) < 0.1:
            omega = math.copysign(0.1, err)
        robot.step(0.0, omega)
    return max_steps


def travel(robot, law: str, stop: StopTest | None = None, *, speed: float = 0.6,
           max_distance: float = 200.0, max_time: float = 600.0, axis: float | None = None) -> TravelResult:
    """Follow ``law`` until the robot enters the next place neighbourhood.

    ``stop(scan, odom)`` is asked every step; it ends the travel only once the
    robot has left the start neighbourhood: after ``LEAVE_DISTANCE`` m of
    odometric travel, and once it has answered False over ``CLEAR_RUN`` m of
    travel in a row.
    Default: a fresh :class:`PlaceCue`. ``axis`` (odometry frame) seeds the
    corridor direction; default the current heading. Ends "blocked" when the
    robot has not moved for 3 s, "timeout" past ``max_distance``/``max_time``.
    """
    follower = LawFollower(law, speed=speed, axis=axis, wide=WIDE_LAWS)
    cue = PlaceCue() if stop is None else None
    start_index = len(robot.trajectory) - 1
    start_dist = robot.odometry.distance
    t0 = robot.time
    armed = False
    clear = 0.0                      # metres travelled since the stop test last said True
    still = 0
    steps = 0
    reason = "timeout"
    while robot.time - t0 < max_time and robot.odometry.distance - start_dist < max_distance:
        scan, odom = robot.scan, robot.odom
        rel_axis = float(wrap_angle(follower.axis - odom.theta)) if follower.axis is not None else 0.0
        here = cue(scan, odom, rel_axis) if cue is not None else bool(stop(scan, odom))
        gone = robot.odometry.distance - start_dist
        if armed and here:
            reason = "stop"
            robot.halt()            # a stopping error, when the robot has one
            break
        if gone >= LEAVE_DISTANCE and clear >= CLEAR_RUN:
            armed = True
        v, omega = follower.command(scan, odom)
        before = robot.odometry.distance
        robot.step(v, omega)
        steps += 1
        clear = 0.0 if here else clear + robot.odometry.distance - before
        still = still + 1 if robot.odometry.distance - before < 0.002 and abs(omega) < 0.05 else 0
        if still >= int(3.0 / robot.dt):
            reason = "blocked"
            break
    return TravelResult(reason, robot.odometry.distance - start_dist, steps, float(follower.axis),
                        start_index, len(robot.trajectory) - 1)


def main(argv: list[str] | None = None) -> int:
    args = sys.argv[1:] if argv is None else argv
    robot = Robot(load(args[0] if args else "aces"), seed=0)
    law = scan_law(robot.scan)
    if law not in TRAVEL_LAWS:
        print(f"no travel from the start pose: the fragment ahead is {law}")
        return 1
    res = travel(robot, law)
    p = robot.pose
    print(f"{law}: {res.reason} after {res.distance:.2f} m, {res.steps} steps; "
          f"true pose ({p.x:.2f}, {p.y:.2f}, {math.degrees(p.theta):.0f} deg)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
