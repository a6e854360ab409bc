"""What one scan shows beside and ahead of the robot, on the robot's own sensing only.

The walls beside the robot (:func:`fit_walls`: a line through the nearest
return per 0.2 m bin along the axis, outliers dropped), the free distance of a
robot-wide sweep (:func:`free_ahead`) and the control law of the fragment
leaving along a direction (:func:`scan_law`, by the rule
:func:`sim.laws.law_rule` the ground truth uses).
The law followers (:mod:`sim.control`) and the stop test (:mod:`sim.placecue`)
read the scan through these.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.lawband import LAW_WALL_M

from .laws import ROBOT_BAND, SWEEP_HALF_WIDTH, geometric_law
from .lidar import Scan


class Wall(NamedTuple):
    """A wall beside the robot, in the robot frame: ``distance`` perpendicular
    to the wall line and ``angle`` of the wall relative to the robot heading."""

    distance: float
    angle: float


class Walls(NamedTuple):
    left: Wall | None
    right: Wall | None


def _line_fit2(x: np.ndarray, y: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Least-squares lines y = a + b x, one per row, over the entries where ``w``."""
    w = w.astype(float)
    sw = np.maximum(w.sum(axis=1), 1e-9)
    xm = (w * x).sum(axis=1) / sw
    ym = (w * y).sum(axis=1) / sw
    dx = (x - xm[:, None]) * w
    sxx = (dx * (x - xm[:, None])).sum(axis=1)
    b = np.where(sxx > 1e-9, (dx * (y - ym[:, None])).sum(axis=1) / np.maximum(sxx, 1e-9), 0.0)
    return ym - b * xm, b


#: The fits of the last scan, keyed by their arguments (the controller and the stop test share them).
_last_fit: dict = {"scan": None, "walls": {}}


def fit_walls(scan: Scan, ahead: float = 2.5, behind: float = 1.5, reach: float = LAW_WALL_M + 0.6,
              bin_size: float = 0.2, min_bins: int = 5, min_span: float = 1.2) -> Walls:
    """The walls beside the robot from one scan (each side ``None`` when too few
    returns lie within ``reach`` on that side between ``behind`` and ``ahead``,
    or the wall found spans less than ``min_span`` along the axis).

    Per side: the nearest return in each ``bin_size`` bin along the robot's
    axis (at the bin's centre), those within 0.3 m of their median kept, a
    least-squares line through them, the returns within 0.1 m of it refitted."""
    args = (ahead, behind, reach, bin_size, min_bins, min_span)
    if _last_fit["scan"] is not scan:
        _last_fit.update(scan=scan, walls={})
    if args in _last_fit["walls"]:
        return _last_fit["walls"][args]
    pts = scan.points()
    x, y = pts[:, 0], pts[:, 1]
    ay = np.abs(y)
    sel = (x > -behind) & (x < ahead) & (ay > 0.05) & (ay < reach)
    x, y, ay = x[sel], y[sel], ay[sel]
    nb = int(math.ceil((ahead + behind) / bin_size))
    key = np.minimum(((x + behind) / bin_size).astype(np.intp), nb - 1) + nb * (y < 0)
    near = np.full(2 * nb, np.inf)
    np.minimum.at(near, key, ay)                 # nearest return per bin, both sides at once
    near = near.reshape(2, nb)
    xs = np.broadcast_to((np.arange(nb) + 0.5) * bin_size - behind, (2, nb))
    ok = np.isfinite(near)
    count = ok.sum(axis=1)
    med = np.sort(near, axis=1)[[0, 1], np.maximum(count // 2, 0)]
    ys = np.where(ok, near, 0.0)
    keep = ok & (np.abs(ys - med[:, None]) < 0.3)
    a, slope = _line_fit2(xs, ys, keep)
    keep = keep & (np.abs(ys - (a[:, None] + slope[:, None] * xs)) < 0.1)
    a, slope = _line_fit2(xs, ys, keep)
    n = keep.sum(axis=1)
    span = np.where(keep, xs, -np.inf).max(axis=1) - np.where(keep, xs, np.inf).min(axis=1)
    out = []
    for i, sign in enumerate((1.0, -1.0)):
        if n[i] < min_bins or a[i] <= 0 or span[i] < min_span:
            out.append(None)
            continue
        ang = math.atan(float(slope[i]))
        out.append(Wall(float(a[i]) * math.cos(ang), sign * ang))
    walls = Walls(*out)
    _last_fit["walls"][args] = walls
    return walls


def fit_walls_wide(scan: Scan, reach: float = ROBOT_BAND.wall_m + 0.6) -> Walls:
    """:func:`fit_walls` as it always was, and for a side where it finds no wall
    (a corridor wider than 3 m: its walls beyond 2.1 m), the wall within the
    robot band's wider ``reach``. A side found by the narrow fit keeps it, so
    corridors of the comfort band are followed exactly as before."""
    narrow = fit_walls(scan)
    if narrow.left is not None and narrow.right is not None:
        return narrow
    wide = fit_walls(scan, reach=reach)
    return Walls(narrow.left if narrow.left is not None else wide.left,
                 narrow.right if narrow.right is not None else wide.right)


def free_ahead(scan: Scan, direction: float = 0.0, half_width: float = SWEEP_HALF_WIDTH) -> float:
    """Free distance of a robot-wide sweep along ``direction`` (robot frame)."""
    pts = scan.points()
    c, s = math.cos(direction), math.sin(direction)
    u = pts[:, 0] * c + pts[:, 1] * s
    v = -pts[:, 0] * s + pts[:, 1] * c
    hit = (u > 0) & (np.abs(v) <= half_width)
    return float(u[hit].min()) if hit.any() else math.inf


def scan_law(scan: Scan, direction: float = 0.0) -> str:
    """The control law of the fragment leaving along ``direction`` (robot frame,
    radians), from the scan alone: the same rule and the same measurement as
    the ground truth (:func:`sim.laws.geometric_law`), made on the walls the
    scan shows (:meth:`Scan.walls`) instead of the world's."""
    return geometric_law(scan.walls(), 0.0, 0.0, direction, band=ROBOT_BAND)
