"""Odometry drift added to a recorded log: a develop proxy for raw odometry (issue 11).

A raw-odometry log's poses drift: headings turn by a small bias per metre
driven, lengths are off by a scale, and each step adds noise. To study what
drift does to the replay without looking at a held-out raw log, a corrected
(develop) log is given such drift: its poses are rebuilt step by step from
their relative motions, each step's turn plus ``heading_deg_per_m`` per metre
and a seeded normal noise, each step's length times ``length_scale``. The
scans are the log's own, so the drifted log shares every scan with the
corrected one and is scored against its truth through
perception.logtruth.carry_to_reference, as the raw Intel log is.

Deterministic: the same seed gives the same poses, byte for byte.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.angles import wrap_angle
from perception.lpm import Pose


class Drift(NamedTuple):
    """heading_deg_per_m: heading bias per metre driven (degrees, counter-clockwise).
    length_scale: every step's length is multiplied by this.
    noise_deg_per_m: standard deviation of a step's heading noise per square root of metre.
    seed: the noise's seed.
    turn_scale: every step's turn is multiplied by this (wheel odometry misjudges turns)."""

    heading_deg_per_m: float = 0.05
    length_scale: float = 1.01
    noise_deg_per_m: float = 0.3
    seed: int = 0
    turn_scale: float = 1.0


#: A harder proxy (session 9, perception.scanmatch): a heading bias ten times the
#: default's, 3 % long steps, noise three times the default's, turns 2 % too large.
STRONG = Drift(heading_deg_per_m=0.5, length_scale=1.03, noise_deg_per_m=1.0, turn_scale=1.02)


def drifted(records, drift: Drift = Drift()):
    """The records with drifting poses (the first pose kept; scans and timestamps unchanged)."""
    if not records:
        return []
    rng = np.random.default_rng(drift.seed)
    out = [records[0]._replace(pose=records[0].pose)]
    x, y, th = records[0].pose
    for prev, rec in zip(records, records[1:]):
        p, q = prev.pose, rec.pose
        c, s = math.cos(p.theta), math.sin(p.theta)
        dx, dy = q.x - p.x, q.y - p.y
        fwd, side = c * dx + s * dy, -s * dx + c * dy          # the step in the robot's frame
        turn = float(wrap_angle(q.theta - p.theta)) * drift.turn_scale
        step = math.hypot(fwd, side)
        turn += math.radians(drift.heading_deg_per_m * step
                             + drift.noise_deg_per_m * math.sqrt(step) * rng.standard_normal())
        fwd, side = fwd * drift.length_scale, side * drift.length_scale
        x += math.cos(th) * fwd - math.sin(th) * side
        y += math.sin(th) * fwd + math.cos(th) * side
        th = float(wrap_angle(th + turn))
        out.append(rec._replace(pose=Pose(x, y, th)))
    return out
