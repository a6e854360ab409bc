"""Local perceptual model (LPM): a bounded log-odds occupancy grid around the robot.

Follows Beeson et al., "Exploiting Local Perceptual Models for Topological
Map-Building", section 4.1: the LPM is a bounded occupancy grid describing the
small-scale space of one place neighbourhood, in which the robot can localise
anywhere.  Each scan marks the cells inside the polygon of its beam ends as
free (every cell along every beam, and the thin wedges between neighbouring
beams) and the cell at a returned beam's end as occupied: one log-odds update
per cell and scan, vectorised (numpy, opencv polygon filling).  The grid can be re-centred on a new point, keeping what it knows
about the cells still inside, so one model can follow the robot or gather
many scans of one neighbourhood.

Units: metres and radians, in one odometry frame chosen by the caller.
"""
from __future__ import annotations

from typing import NamedTuple

import cv2
import numpy as np

UNKNOWN = 0
FREE = 1
OCCUPIED = 2


class LpmError(ValueError):
    """Bad input to the local perceptual model (scan, pose or configuration)."""


class Pose(NamedTuple):
    """Robot pose in the odometry frame: metres and radians (counter-clockwise)."""

    x: float
    y: float
    theta: float


class Scan(NamedTuple):
    """One range scan.

    ranges: metres, one per beam; a value >= max_range or not finite means no return.
    angles: radians, beam direction relative to the robot heading (counter-clockwise).
    max_range: metres, the sensor's maximum range.
    """

    ranges: np.ndarray
    angles: np.ndarray
    max_range: float


class LpmConfig(NamedTuple):
    """Size and sensor model of the LPM.

    size_m: side of the square grid (metres); resolution_m: cell side (metres).
    l_free / l_occ: log-odds added for a free / occupied observation;
    l_min / l_max: clamping bounds; free_threshold / occ_threshold classify cells.
    no_return_free_m: how far a no-return beam is taken as evidence of free space.
    """

    size_m: float = 12.0
    resolution_m: float = 0.05
    l_free: float = -0.4
    l_occ: float = 0.85
    l_min: float = -4.0
    l_max: float = 4.0
    free_threshold: float = -0.3
    occ_threshold: float = 0.5
    no_return_free_m: float = 8.0


def make_scan(ranges, angles, max_range: float) -> Scan:
    """Validate and build a Scan (arrays of equal length, positive max range)."""
    r = np.asarray(ranges, dtype=float).ravel()
    a = np.asarray(angles, dtype=float).ravel()
    if r.shape != a.shape:
        raise LpmError(f"scan has {r.size} ranges but {a.size} beam angles")
    if not (np.isfinite(max_range) and max_range > 0):
        raise LpmError(f"scan max_range must be a positive number, got {max_range!r}")
    if not np.all(np.isfinite(a)):
        raise LpmError("scan beam angles must be finite")
    if np.any(r[np.isfinite(r)] < 0):
        raise LpmError("scan ranges must not be negative")
    return Scan(r, a, float(max_range))


class LocalPerceptualModel:
    """A square log-odds occupancy grid centred on `center` (odometry frame).

    Row index grows with y, column index with x: cell (row, col) covers
    x in [x0 + col*res, x0 + (col+1)*res), y likewise, where (x0, y0) is the
    grid's lower-left corner.
    """

    def __init__(self, center_xy: tuple[float, float] = (0.0, 0.0), config: LpmConfig = LpmConfig()):
        if config.resolution_m <= 0 or config.size_m <= config.resolution_m:
            raise LpmError(f"LPM needs 0 < resolution_m < size_m, got {config.resolution_m}, {config.size_m}")
        self.config = config
        self.n = int(round(config.size_m / config.resolution_m))
        self.log_odds = np.zeros((self.n, self.n), dtype=np.float32)
        self._set_origin(center_xy)

    # ---- geometry -------------------------------------------------------
    def _set_origin(self, center_xy) -> None:
        res = self.config.resolution_m
        # snap the corner to the cell lattice so re-centring shifts by whole cells
        self.origin = (
            float(np.round((center_xy[0] - self.n * res / 2) / res) * res),
            float(np.round((center_xy[1] - self.n * res / 2) / res) * res),
        )

    @property
    def resolution(self) -> float:
        return self.config.resolution_m

    @property
    def center(self) -> tuple[float, float]:
        half = self.n * self.config.resolution_m / 2
        return (self.origin[0] + half, self.origin[1] + half)

    def world_to_cell(self, xy) -> np.ndarray:
        """(..., 2) metres -> (..., 2) integer (row, col); may lie outside the grid."""
        xy = np.asarray(xy, dtype=float)
        res = self.config.resolution_m
        col = np.floor((xy[..., 0] - self.origin[0]) / res).astype(np.int64)
        row = np.floor((xy[..., 1] - self.origin[1]) / res).astype(np.int64)
        return np.stack([row, col], axis=-1)

    # ---- updates ----------------------------------------------------------
    def recenter(self, center_xy: tuple[float, float]) -> None:
        """Move the grid to a new centre, keeping the log-odds of cells that stay inside."""
        old_origin = self.origin
        self._set_origin(center_xy)
        res = self.config.resolution_m
        dc = int(round((self.origin[0] - old_origin[0]) / res))
        dr = int(round((self.origin[1] - old_origin[1]) / res))
        if dr == 0 and dc == 0:
            return
        shifted = np.zeros_like(self.log_odds)
        n = self.n
        src_r = slice(max(dr, 0), min(n + dr, n))
        dst_r = slice(max(-dr, 0), min(n - dr, n))
        src_c = slice(max(dc, 0), min(n + dc, n))
        dst_c = slice(max(-dc, 0), min(n - dc, n))
        if src_r.start < src_r.stop and src_c.start < src_c.stop:
            shifted[dst_r, dst_c] = self.log_odds[src_r, src_c]
        self.log_odds = shifted

    def update(self, scan: Scan, pose: Pose) -> None:
        """Integrate one scan taken at `pose`: free along each beam, occupied at returns."""
        if not all(np.isfinite(v) for v in pose):
            raise LpmError(f"pose must be finite, got {pose!r}")
        cfg = self.config
        res = cfg.resolution_m
        ranges = np.asarray(scan.ranges, dtype=float)
        hit = np.isfinite(ranges) & (ranges < scan.max_range) & (ranges > 0)
        free_len = np.where(hit, ranges, min(scan.max_range, cfg.no_return_free_m))
        free_len = np.where(np.isfinite(free_len), free_len, 0.0)
        # no beam needs to go further than the grid's diagonal from the robot
        reach = np.hypot(pose.x - self.center[0], pose.y - self.center[1]) + self.n * res * 0.75
        free_len = np.minimum(free_len, reach)
        angles = pose.theta + np.asarray(scan.angles, dtype=float)
        dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (B, 2)

        # free space: the polygon fanned out by the beam ends (robot, end 0, end 1, ...), filled by
        # opencv; it leaves no gaps between diverging beams, which sparse 180-degree logs need
        # stop half a cell short of each return, so the fan never spills past the wall it hit
        fan_len = np.where(hit, np.maximum(free_len - 0.5 * res, 0.0), free_len)
        ends_free = np.array([pose.x, pose.y])[None, :] + fan_len[:, None] * dirs
        free_mask = np.zeros((self.n, self.n), dtype=np.uint8)
        if len(ends_free):
            poly = np.vstack([[pose.x, pose.y], ends_free])
            cols = (poly[:, 0] - self.origin[0]) / res
            rows = (poly[:, 1] - self.origin[1]) / res
            shift = 4  # sub-cell precision for opencv's fixed-point polygon filling
            pts = np.round(np.stack([cols, rows], axis=1) * (1 << shift)).astype(np.int32)
            cv2.fillPoly(free_mask, [pts.reshape(-1, 1, 2)], 1, lineType=cv2.LINE_8, shift=shift)
        free_mask = free_mask.astype(bool)
        occ_mask = np.zeros((self.n, self.n), dtype=bool)
        if np.any(hit):
            ends = np.array([pose.x, pose.y])[None, :] + ranges[hit, None] * dirs[hit]
            rc = self.world_to_cell(ends)
            inside = (rc[:, 0] >= 0) & (rc[:, 0] < self.n) & (rc[:, 1] >= 0) & (rc[:, 1] < self.n)
            rc = rc[inside]
            occ_mask[rc[:, 0], rc[:, 1]] = True
        free_mask &= ~occ_mask
        self.log_odds[free_mask] += cfg.l_free
        self.log_odds[occ_mask] += cfg.l_occ
        np.clip(self.log_odds, cfg.l_min, cfg.l_max, out=self.log_odds)

    # ---- views ----------------------------------------------------------------
    def occupancy(self) -> np.ndarray:
        """Tri-state grid (uint8): UNKNOWN, FREE or OCCUPIED per cell."""
        out = np.full((self.n, self.n), UNKNOWN, dtype=np.uint8)
        out[self.log_odds <= self.config.free_threshold] = FREE
        out[self.log_odds >= self.config.occ_threshold] = OCCUPIED
        return out

    def copy(self) -> "LocalPerceptualModel":
        other = LocalPerceptualModel(self.center, self.config)
        other.origin = self.origin
        other.log_odds = self.log_odds.copy()
        return other


def build_lpm(scans_and_poses, center_xy, config: LpmConfig = LpmConfig()) -> LocalPerceptualModel:
    """An LPM centred at `center_xy` from an iterable of (Scan, Pose) pairs."""
    lpm = LocalPerceptualModel(center_xy, config)
    for scan, pose in scans_and_poses:
        lpm.update(scan, pose)
    return lpm
