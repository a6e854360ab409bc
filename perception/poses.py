"""Pose algebra for (x, y, theta) poses: one definition of a pose seen from
another and of a pose moved by a relative one, used by scan matching, loop
closure and a drifting log's truth (metres, radians).

>>> [round(float(v), 6) for v in relative((1.0, 0.0, math.pi / 2), (1.0, 2.0, math.pi))]
[2.0, 0.0, 1.570796]
>>> [round(float(v), 6) for v in compose((1.0, 0.0, math.pi / 2), (2.0, 0.0, math.pi / 2))]
[1.0, 2.0, -3.141593]
"""
from __future__ import annotations

import math

import numpy as np

from perception.angles import wrap_angle


def relative(a, b) -> np.ndarray:
    """Pose b in the frame of pose a."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy, float(wrap_angle(b[2] - a[2]))])


def compose(a, rel) -> np.ndarray:
    """Pose a moved by ``rel`` (given in a's frame)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([a[0] + c * rel[0] - s * rel[1], a[1] + s * rel[0] + c * rel[1],
                     float(wrap_angle(a[2] + rel[2]))])
