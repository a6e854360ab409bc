"""Angles in radians: one definition of wrapping, used by sim, perception and bridge.

>>> round(wrap_angle(3 * math.pi / 2), 6)
-1.570796
>>> round(angle_diff(math.radians(350), math.radians(10)), 6)
0.349066
"""
from __future__ import annotations

import math

TAU = 2.0 * math.pi


def wrap_angle(angle):
    """An angle (float or numpy array, radians) wrapped into [-pi, pi)."""
    return (angle + math.pi) % TAU - math.pi


def angle_diff(a, b):
    """Unsigned difference of two directions (radians), in [0, pi]."""
    return abs(wrap_angle(a - b))
