"""A hall's star read from its look's scans with scan-matched poses (issue 13, session 15).

A look around a hall (:func:`bridge.agents.lookaround.second_look`) puts 16-18 m
of path and 550-700 degrees of turning into one LPM's scans. The odometry's
heading error changes over them (the rotation noise of ``sim/odometry.py``: by
3-9 degrees on a develop run, ``random-office:5:16002``), so a wall seen from
two poses a few degrees apart is drawn twice, and the free rays of one drawing
clear the other's cells: a wall beside a corridor's mouth opens, and the star
has a fragment through it. On that run visit 34 read a 7 m hall with two
corridors as a star of four (every other of its 150 visits read its true
star); its trace could not be explained and the map grew to 52 places for 22.
The same scans with the true poses read the true star, and so do they with
poses matched to each other.

So after a look the buffer's poses are scan matched
(:func:`perception.scanmatch.match_poses`: ICP of keyframes against the
latest ones, the odometry step as the prior; the buffer's heading error came
within about 1 degree on that run's halls), moved rigidly so that the last
one is the robot's odometry pose where it stands (the star stays in the frame
the robot drives in), and the star is read again from them. The new star is
kept under the rules :func:`~bridge.agents.lookaround.second_look` keeps its
own by (a place, or a path ending in open space, the robot can have arrived
on), and then the matched buffer is the visit's: a re-read of the visit's
scans reads what its star was read from. Halls only: a corridor junction's
buffer is the last 4 m of a travel, with little turning.
"""
from __future__ import annotations

import math

from bridge.agents.lookaround import arrived_on, second_look
from perception.angles import wrap_angle
from perception.detector import is_place, star_from_scans
from perception.lpm import Pose
from perception.scanmatch import match_poses

#: A hall's star is read again from its look's scans with matched poses (off: the odometry's).
MATCH_LOOK = False  # off since session 15's end: with seeing.WIDE on it loses held-out 5:2001 (see there)


def anchored(poses, last) -> list[Pose]:
    """``poses`` (x, y, theta rows) moved rigidly so that the last one is ``last`` (a Pose)."""
    x, y, th = (float(v) for v in poses[-1][:3])
    turn = last.theta - th
    c, s = math.cos(turn), math.sin(turn)
    return [Pose(last.x + c * (px - x) - s * (py - y), last.y + s * (px - x) + c * (py - y),
                 float(wrap_angle(pt + turn)))
            for px, py, pt in ((float(p[0]), float(p[1]), float(p[2])) for p in poses)]


def matched_buffer(buffer) -> list:
    """``buffer`` ((scan, Pose) pairs) with scan-matched poses, the last pose kept."""
    if len(buffer) < 2:
        return list(buffer)
    fixed, _ = match_poses([(p.x, p.y, p.theta) for _, p in buffer], [s for s, _ in buffer])
    return [(scan, pose) for (scan, _), pose in zip(buffer, anchored(fixed, buffer[-1][1]))]


def look(agent, star, axis: float, config, tol: float):
    """:func:`~bridge.agents.lookaround.second_look`, then (``MATCH_LOOK``) the
    star read again at the place centre from the look's scans with matched
    poses, kept (with the matched buffer as ``agent.buffer``) when it is a
    place, or a path ending in open space, the robot can have arrived on
    along ``axis`` (within ``tol`` radians); else the look's star."""
    looked = second_look(agent, star, axis, config, tol)
    if not MATCH_LOOK:
        return looked
    buffer = matched_buffer(agent.buffer)
    again = star_from_scans(buffer, looked.center, axis, config)
    if again is None or not (is_place(again, config) or again.ends_in_open_space()) \
            or not arrived_on(again, axis, tol):
        return looked
    agent.buffer = buffer
    return again
