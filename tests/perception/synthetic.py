"""Synthetic worlds for perception tests: free-space rectangles rasterised into an occupancy
world, and a vectorised range sensor that ray-casts scans in it (no simulator needed)."""
from __future__ import annotations

import math

import numpy as np

from perception.carmen import LaserRecord
from perception.lpm import LocalPerceptualModel, LpmConfig, Pose, Scan

WORLD_RES = 0.025


def segment_ranges(walls, pose, angles: np.ndarray) -> np.ndarray:
    """Exact ranges from pose (x, y, theta) along robot-frame beam ``angles`` to
    wall segments (x0, y0, x1, y1); inf where a beam meets none."""
    x, y, th = pose
    d = np.column_stack((np.cos(angles + th), np.sin(angles + th)))
    seg = np.asarray(walls, dtype=float)
    e = seg[:, 2:] - seg[:, :2]
    w = seg[:, :2] - np.array([x, y])
    den = d[:, None, 0] * e[None, :, 1] - d[:, None, 1] * e[None, :, 0]
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (w[None, :, 0] * e[None, :, 1] - w[None, :, 1] * e[None, :, 0]) / den
        u = (w[None, :, 0] * d[:, None, 1] - w[None, :, 1] * d[:, None, 0]) / den
    hit = (np.abs(den) > 1e-12) & (t > 0) & (u >= 0) & (u <= 1)
    return np.where(hit, t, np.inf).min(axis=1)


class World:
    """A boolean wall grid: everything is wall except the given free rectangles (x0, y0, x1, y1)."""

    def __init__(self, free_rects, extent=(-10.0, -10.0, 10.0, 10.0), walls=()):
        self.x0, self.y0, x1, y1 = extent
        w = int(round((x1 - self.x0) / WORLD_RES))
        h = int(round((y1 - self.y0) / WORLD_RES))
        self.wall = np.ones((h, w), dtype=bool)
        for rx0, ry0, rx1, ry1 in free_rects:
            self.wall[self._r(ry0):self._r(ry1), self._c(rx0):self._c(rx1)] = False
        for rx0, ry0, rx1, ry1 in walls:
            self.wall[self._r(ry0):self._r(ry1), self._c(rx0):self._c(rx1)] = True

    def _r(self, y):
        return int(round((y - self.y0) / WORLD_RES))

    def _c(self, x):
        return int(round((x - self.x0) / WORLD_RES))

    def scan(self, pose: Pose, n_beams: int = 360, max_range: float = 10.0, fov: float = 2 * math.pi) -> Scan:
        """Ray-cast a scan; beams that hit nothing within max_range report max_range (no return)."""
        if fov >= 2 * math.pi - 1e-9:
            angles = np.arange(n_beams) * 2 * math.pi / n_beams - math.pi
        else:
            angles = -fov / 2 + np.arange(n_beams) * fov / (n_beams - 1)
        t = np.arange(0.0, max_range, WORLD_RES / 2)
        a = pose.theta + angles
        xs = pose.x + t[None, :] * np.cos(a)[:, None]
        ys = pose.y + t[None, :] * np.sin(a)[:, None]
        r = np.floor((ys - self.y0) / WORLD_RES).astype(int)
        c = np.floor((xs - self.x0) / WORLD_RES).astype(int)
        outside = (r < 0) | (r >= self.wall.shape[0]) | (c < 0) | (c >= self.wall.shape[1])
        hit = outside.copy()
        inside = ~outside
        hit[inside] = self.wall[r[inside], c[inside]]
        first = np.where(hit.any(axis=1), hit.argmax(axis=1), -1)
        ranges = np.where(first >= 0, t[np.maximum(first, 0)], max_range)
        return Scan(ranges, angles, max_range)


def lpm_at(world: World, poses, config: LpmConfig = LpmConfig(), center=None, **scan_kw) -> LocalPerceptualModel:
    """An LPM centred at the first pose (or `center`) from scans taken at each pose."""
    poses = [Pose(*p) for p in poses]
    lpm = LocalPerceptualModel(center or (poses[0].x, poses[0].y), config)
    for p in poses:
        lpm.update(world.scan(p, **scan_kw), p)
    return lpm


# corridors 2 m wide, arms 6+ m long, centred at the origin
def corridor_straight():
    return World([(-10, -1, 10, 1)])


def corridor_l():
    """Arms to +x and +y from the corner at the origin."""
    return World([(-1, -1, 10, 1), (-1, -1, 1, 10)])


def corridor_t():
    """Through corridor along x, stem to -y."""
    return World([(-10, -1, 10, 1), (-1, -10, 1, 1)])


def corridor_plus():
    return World([(-10, -1, 10, 1), (-1, -10, 1, 10)])


def corridor_dead_end():
    """Corridor from the dead end at x = -1 towards +x."""
    return World([(-1, -1, 10, 1)])


def corridor_with_door():
    """A straight corridor with a 0.9 m door at x = 0 into a 4 x 4 m room to +y."""
    return World([(-10, -1, 10, 1), (-0.45, 0.9, 0.45, 1.25), (-2, 1.25, 2, 5.25)])


def corridor_with_alcove():
    """A straight corridor with a 1.2 m wide, 1 m deep alcove to +y at x = 0 (no fragment)."""
    return World([(-10, -1, 10, 1), (-0.6, 0.9, 0.6, 2.0)])


def two_tees():
    """A corridor along x (|x| < 12) with stems to -y at x = -4 and x = 4: two T junctions."""
    return World([(-12, -1, 12, 1), (-5, -12, -3, 1), (3, -12, 5, 1)], extent=(-14, -14, 14, 4))


def drive(world: World, waypoints, step: float = 0.25, **scan_kw):
    """LaserRecord-like records along straight legs between waypoints (heading along each leg)."""
    records = []
    for (x0, y0), (x1, y1) in zip(waypoints, waypoints[1:]):
        n = max(1, int(round(math.dist((x0, y0), (x1, y1)) / step)))
        th = math.atan2(y1 - y0, x1 - x0)
        for k in range(n):
            p = Pose(x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, th)
            records.append(LaserRecord(world.scan(p, **scan_kw), p, p, float(len(records))))
    return records
