"""Do two visits' scans coincide in the log's frame? Evidence that their poses agree.

A log's poses drift with the path driven (raw odometry) or not at all (a
SLAM-corrected log), and a log does not say which. The scans say it: put the
beam ends of each visit's scans (the stretch of trajectory within
``gather_m`` of its place centre) at their poses; when the two visits stood
at one place and the poses between them did not drift, the walls of one lie
on the walls of the other, and no small shift or turn of one makes them
agree better. When the poses drifted (a loop driven on raw odometry) the
walls are offset and some shift fits better; when the two visits stood at
two places the walls differ. A correlative check (the score of each shift
and turn on a grid of offsets, each beam end of one visit counting when a
beam end of the other lies within ``hit_m``) over the region around the two
visits: the pair *coincides* when the unshifted score is at least
``min_agree`` both ways and no offset beyond ``still_m`` / ``still_deg`` scores
more than ``margin`` above it.

This measures the pose error between two visits from the data, where a
drift allowance per metre driven (asp/position.lp, pos_drift) can only
assume it (extension P4, docs/SPEC-extensions.md). Metres and radians, the
log's frame.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import cv2
import numpy as np

from perception.stays import stay_indices


class CoincideConfig(NamedTuple):
    """gather_m: the scans taken within this of a visit's centre are its scans.
    reach_m: beam ends within this of the midpoint of the two visits count.
    near_m: only visits whose positions are this close are compared.
    cell_m: raster of the distance transform; hit_m: a beam end agrees within this.
    search_m, step_m, search_deg, step_deg: the offsets tried (shift, turn about the midpoint).
    still_m, still_deg: offsets this small are the poses as they are.
    min_agree: the least share of beam ends that agree, unshifted, each way.
    margin: how much better a farther offset may score before the poses are judged off.
    min_points: fewer beam ends than this in the region: no judgement."""

    gather_m: float = 4.0
    reach_m: float = 5.0
    near_m: float = 1.5
    cell_m: float = 0.05
    hit_m: float = 0.1
    search_m: float = 0.6
    step_m: float = 0.1
    search_deg: float = 6.0
    step_deg: float = 2.0
    still_m: float = 0.15
    still_deg: float = 2.0
    min_agree: float = 0.5
    margin: float = 0.05
    min_points: int = 100


class Agreement(NamedTuple):
    """unshifted: share of beam ends that agree as the poses are (the lower of the two ways);
    forward: the same, the first cloud's beam ends against the second's (what the offsets move);
    best: the best share over the offsets tried, at shift (dx, dy) m and turn dtheta rad."""

    unshifted: float
    forward: float
    best: float
    dx: float
    dy: float
    dtheta: float


def scan_points(records, indices, centre, reach_m: float) -> np.ndarray:
    """Beam ends (N x 2, log frame) of records[indices] that lie within reach_m of centre."""
    chunks = []
    for i in indices:
        scan, pose = records[i].scan, records[i].pose
        ok = np.isfinite(scan.ranges) & (scan.ranges < scan.max_range)
        r, a = scan.ranges[ok], scan.angles[ok] + pose.theta
        chunks.append(np.stack([pose.x + r * np.cos(a), pose.y + r * np.sin(a)], axis=1))
    pts = np.concatenate(chunks) if chunks else np.zeros((0, 2))
    return pts[np.hypot(pts[:, 0] - centre[0], pts[:, 1] - centre[1]) <= reach_m]


class _Field(NamedTuple):
    """Distance (m) to the nearest beam end of one cloud, on a raster."""

    dist: np.ndarray
    origin: np.ndarray
    cell_m: float

    def hits(self, pts: np.ndarray, hit_m: float) -> float:
        rc = np.floor((pts - self.origin) / self.cell_m).astype(int)
        h, w = self.dist.shape
        inside = (rc[:, 0] >= 0) & (rc[:, 0] < h) & (rc[:, 1] >= 0) & (rc[:, 1] < w)
        near = np.zeros(len(pts), dtype=bool)
        near[inside] = self.dist[rc[inside, 0], rc[inside, 1]] <= hit_m
        return float(near.mean()) if len(pts) else 0.0


def _field(pts: np.ndarray, centre, config: CoincideConfig) -> _Field:
    half = config.reach_m + config.search_m + 1.0
    origin = np.array(centre, dtype=float) - half
    n = int(math.ceil(2 * half / config.cell_m))
    grid = np.ones((n, n), dtype=np.uint8)
    rc = np.floor((pts - origin) / config.cell_m).astype(int)
    ok = (rc >= 0).all(axis=1) & (rc < n).all(axis=1)
    grid[rc[ok, 0], rc[ok, 1]] = 0
    dist = cv2.distanceTransform(grid, cv2.DIST_L2, 5) * config.cell_m
    return _Field(dist, origin, config.cell_m)


def _offsets(config: CoincideConfig):
    shifts = np.arange(-config.search_m, config.search_m + 1e-9, config.step_m)
    turns = np.radians(np.arange(-config.search_deg, config.search_deg + 1e-9, config.step_deg))
    for t in turns:
        for dx in shifts:
            for dy in shifts:
                yield float(dx), float(dy), float(t)


def agreement(a: np.ndarray, b: np.ndarray, centre, config: CoincideConfig = CoincideConfig()) -> Agreement:
    """How the beam ends ``a`` agree with ``b`` as they are and under the best offset of ``a``
    (shifted, turned about ``centre``)."""
    fb, fa = _field(b, centre, config), _field(a, centre, config)
    forward = fb.hits(a, config.hit_m)
    unshifted = min(forward, fa.hits(b, config.hit_m))
    rel = a - np.asarray(centre, dtype=float)
    best = (-1.0, 0.0, 0.0, 0.0)
    for dx, dy, t in _offsets(config):
        c, s = math.cos(t), math.sin(t)
        moved = rel @ np.array([[c, s], [-s, c]]) + np.asarray(centre) + (dx, dy)
        score = fb.hits(moved, config.hit_m)
        if score > best[0] + 1e-12:
            best = (score, dx, dy, t)
    return Agreement(unshifted, forward, *best)


def coincides(agree: Agreement, config: CoincideConfig = CoincideConfig()) -> bool:
    """The poses agree: enough beam ends agree unshifted and no farther offset fits clearly better."""
    if agree.unshifted < config.min_agree:
        return False
    far = (math.hypot(agree.dx, agree.dy) > config.still_m
           or abs(agree.dtheta) > math.radians(config.still_deg))
    return not (far and agree.best > agree.forward + config.margin)


def _thin(pts: np.ndarray, most: int) -> np.ndarray:
    """At most ``most`` of the points, every k-th (deterministic)."""
    if len(pts) <= most:
        return pts
    return pts[::int(math.ceil(len(pts) / most))]


def visit_position(records, visit) -> tuple[float, float]:
    """Where the robot stood nearest the visit's place centre (the log's frame)."""
    pose = records[visit.nearest_record(records)].pose
    return (pose.x, pose.y)


def coincident_pairs(records, visits, config: CoincideConfig = CoincideConfig(),
                     most_points: int = 1500) -> list[tuple[int, int]]:
    """(u, t), u < t, of the visits (perception.segconfig.Visit: first, last, core_xy) that
    stood within ``near_m`` of each other and whose scans coincide in the log's frame."""
    xy = np.array([r.pose[:2] for r in records], dtype=float)
    at = [visit_position(records, v) for v in visits]
    stays = [stay_indices(xy, v.first, v.last, v.core_xy, config.gather_m) for v in visits]
    out = []
    for t in range(len(visits)):
        for u in range(t):
            if math.dist(at[t], at[u]) > config.near_m:
                continue
            mid = ((at[t][0] + at[u][0]) / 2, (at[t][1] + at[u][1]) / 2)
            a = _thin(scan_points(records, stays[t], mid, config.reach_m), most_points)
            b = _thin(scan_points(records, stays[u], mid, config.reach_m), most_points)
            if min(len(a), len(b)) >= config.min_points and coincides(agreement(a, b, mid, config), config):
                out.append((u, t))
    return out
