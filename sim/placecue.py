"""The default stop test of a travel: a scan-only detector of place neighbourhoods.

:class:`PlaceCue` says when the robot, travelling along a corridor axis, has
entered the next place neighbourhood: abreast of a side opening wide and deep
enough to be a junction (doors, alcoves and cubicles are narrower or
shallower), facing a close wall (a dead end or a corner), or at the centre of
open space. It reads only the robot's scan, through :mod:`sim.scanview`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from perception.angles import wrap_angle
from perception.lawband import LAW_WALL_M

from .geometry import Pose
from .lidar import Scan
from .scanview import fit_walls, free_ahead

#: A dead end: free distance ahead (robot-wide sweep) below this stops travel.
STOP_FRONT = 1.0
#: Side openings narrower than this (along the axis) are doors, alcoves, cubicles.
MIN_OPENING = 1.4
#: ... and so are openings shallower than this beyond the wall line.
MIN_DEPTH = 1.5
#: An opening wider than this on both sides is open space: settle at its centre.
OPEN_WIDTH = 3.0
#: A side opening stops the robot abreast of its middle, or this far past its start ...
CENTRE_CAP = 1.5
#: ... within this distance past that point (an opening left behind is no cue).
CENTRE_WINDOW = 0.4


@dataclass
class Gap:
    """A run of beams passing a side wall line: axis extent at the wall line,
    depth beyond it."""

    start: float
    end: float
    depth: float

    @property
    def width(self) -> float:
        return self.end - self.start


class _AxisView:
    """A scan's beams seen from an axis (robot frame): angle from it, its sine,
    lateral range."""

    __slots__ = ("phi", "sin", "lateral", "none")

    def __init__(self, scan: Scan, axis: float):
        self.phi = wrap_angle(scan.angles - axis)
        self.sin = np.sin(self.phi)
        self.none = ~np.isfinite(scan.ranges)          # no return: passes any wall line
        self.lateral = np.where(self.none, 0.0, scan.ranges) * self.sin


_SIN20 = math.sin(math.radians(20))


def _gaps(view: _AxisView, distance: float, side: float, margin: float = 0.1) -> list[Gap]:
    """Openings in the wall line ``distance`` m to one side (``side`` +1 left,
    -1 right) of the axis: runs of beams that pass the line by more than
    ``margin``, with their extent along the axis where they cross the line
    and their depth beyond it."""
    look = np.flatnonzero(side * view.sin > _SIN20)
    lateral = np.where(view.none[look], np.inf, side * view.lateral[look])
    pas = lateral > distance + margin
    if not pas.any():
        return []
    x_c = distance / np.tan(side * view.phi[look])
    edges = np.diff(np.concatenate([[0], pas.astype(np.int8), [0]]))
    gaps = []
    for s0, e0 in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)):
        xs = x_c[s0:e0]
        gaps.append(Gap(float(xs.min()), float(xs.max()), float(lateral[s0:e0].max()) - distance))
    return gaps


class PlaceCue:
    """The default stop test: a scan-only detector of place neighbourhoods.

    Stops (returns True) when the robot

    - is abreast of the middle (up to ``CENTRE_WINDOW`` past it) of a side
      opening at least ``MIN_OPENING`` wide
      and ``MIN_DEPTH`` deep (a junction; doors, alcoves and cubicle openings
      are narrower or shallower), or ``CENTRE_CAP`` past the start of a wider one;
    - faces a wall closer than ``STOP_FRONT`` (a dead end or a corner);
    - has entered open space (openings wider than ``OPEN_WIDTH`` on both
      sides, as at a hall or atrium) and reached its centre along the axis,
      where the returns ahead and behind balance (hill-climbing, in the SSH
      sense, to a symmetric point).

    The corridor axis and wall distances come from :func:`fit_walls`; the last
    wall distance seen on each side stands in while that wall is missing
    (1 m before any is seen).
    """

    def __init__(self):
        self.half = [1.0, 1.0]        # remembered wall distance, left / right

    def __call__(self, scan: Scan, odom: Pose, axis: float = 0.0) -> bool:
        walls = fit_walls(scan)
        for i, w in enumerate(walls):
            if w is not None and w.distance < LAW_WALL_M + 0.3:
                self.half[i] = w.distance
        if free_ahead(scan, axis) < STOP_FRONT:
            return True
        wide = []
        hit = False
        view = _AxisView(scan, axis)
        for i, side in enumerate((1.0, -1.0)):
            gaps = [g for g in _gaps(view, self.half[i], side)
                    if g.width >= MIN_OPENING and g.depth >= MIN_DEPTH and g.start <= 0.0 <= g.end]
            for g in gaps:
                if -CENTRE_WINDOW <= min((g.start + g.end) / 2, g.start + CENTRE_CAP) <= 0.0:
                    hit = True
                wide.append(g.width >= OPEN_WIDTH)
        if len(wide) >= 2 and all(wide):
            return self._centred(scan, axis)
        return hit

    @staticmethod
    def _centred(scan: Scan, axis: float) -> bool:
        """Whether the returns ahead no longer outrange those behind."""
        ang = wrap_angle(scan.angles - axis)
        diffs = []
        for deg in range(15, 76, 5):
            a = math.radians(deg)
            for s in (1.0, -1.0):
                f = scan.ranges[int(np.argmin(np.abs(wrap_angle(ang - s * a))))]
                b = scan.ranges[int(np.argmin(np.abs(wrap_angle(ang - s * (math.pi - a)))))]
                if math.isfinite(f) and math.isfinite(b):
                    diffs.append(f - b)
        return bool(diffs) and float(np.median(diffs)) <= 0.0

