"""A sliding pass grid: the log-odds occupancy of a window of scans, kept incrementally.

perception.passes asks, every half metre of a run, what the scans of the
current pass show around the robot.  Rebuilding an LPM from twenty to sixty
scans each time costs more than the question; but consecutive windows share
nearly all their scans.  This grid covers the whole run (one world-aligned
lattice) and holds the *sum* of the log-odds updates of the scans in the
window: a scan entering adds its update, a scan leaving subtracts it, so
each scan is drawn twice, not once per keyframe.  ``crop`` cuts an LPM-sized
tri-state occupancy grid out of it around any point.

The update of one scan is the LPM's (perception.lpm): the fan polygon of the
beam ends is free, the cells of returns are occupied.  Two differences, both
small: the sum is clamped when cropped, not after each scan, and a beam is
followed at most ``beam_cap_m`` (a return beyond it counts as free space up to
it), enough for any crop around a scan of the window.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import cv2
import numpy as np

from perception.lpm import FREE, OCCUPIED, UNKNOWN, LpmConfig


class Crop(NamedTuple):
    """A tri-state occupancy grid (perception.lpm's UNKNOWN / FREE / OCCUPIED) and where its
    cell (0, 0)'s lower-left corner lies (metres)."""

    occupancy: np.ndarray
    origin: tuple[float, float]
    resolution: float


class PassGrid:
    """Sum of the log-odds updates of the scans currently in the window (module docstring)."""

    def __init__(self, poses_xy: np.ndarray, config: LpmConfig, beam_cap_m: float = 10.0):
        res = config.resolution_m
        margin = beam_cap_m + config.size_m
        lo = np.floor((np.asarray(poses_xy).min(axis=0) - margin) / res) * res
        hi = np.asarray(poses_xy).max(axis=0) + margin
        self.config = config
        self.beam_cap_m = beam_cap_m
        self.origin = (float(lo[0]), float(lo[1]))
        self.shape = (int(math.ceil((hi[1] - lo[1]) / res)), int(math.ceil((hi[0] - lo[0]) / res)))
        self.sum = np.zeros(self.shape, dtype=np.float32)
        self.members: set[int] = set()
        self._cached: dict[int, tuple] = {}
        self._half = int(math.ceil(beam_cap_m / res)) + 2

    def set_window(self, scans_by_index: dict) -> None:
        """Make the window hold exactly these scans ({index: (scan, pose)})."""
        for i in sorted(self.members - scans_by_index.keys()):
            self._draw(*self._cached.pop(i), -1.0)
            self.members.discard(i)
        for i in sorted(scans_by_index.keys() - self.members):
            scan, pose = scans_by_index[i]
            self._cached[i] = (scan, pose)
            self._draw(scan, pose, 1.0)
            self.members.add(i)

    def _draw(self, scan, pose, sign: float) -> None:
        """Add (sign 1) or take away (sign -1) one scan's update."""
        cfg, res, half = self.config, self.config.resolution_m, self._half
        r0 = int((pose.y - self.origin[1]) / res) - half
        c0 = int((pose.x - self.origin[0]) / res) - half
        size = 2 * half + 1
        r0c, c0c = max(r0, 0), max(c0, 0)
        r1c, c1c = min(r0 + size, self.shape[0]), min(c0 + size, self.shape[1])
        if r0c >= r1c or c0c >= c1c:
            return
        free, occ = _scan_masks(scan, pose, (self.origin[0] + c0 * res, self.origin[1] + r0 * res), size,
                                res, min(cfg.no_return_free_m, self.beam_cap_m), self.beam_cap_m)
        sub = (slice(r0c - r0, r1c - r0), slice(c0c - c0, c1c - c0))
        window = self.sum[r0c:r1c, c0c:c1c]
        window[free[sub]] += sign * cfg.l_free
        window[occ[sub]] += sign * cfg.l_occ

    def crop(self, center_xy) -> Crop:
        """The tri-state occupancy of an LPM-sized square (config.size_m) centred on a point."""
        cfg, res = self.config, self.config.resolution_m
        n = int(round(cfg.size_m / res))
        c0 = int(round((center_xy[0] - n * res / 2 - self.origin[0]) / res))
        r0 = int(round((center_xy[1] - n * res / 2 - self.origin[1]) / res))
        out = np.full((n, n), UNKNOWN, dtype=np.uint8)
        rs, cs = slice(max(r0, 0), min(r0 + n, self.shape[0])), slice(max(c0, 0), min(c0 + n, self.shape[1]))
        if rs.start < rs.stop and cs.start < cs.stop:
            part = np.clip(self.sum[rs, cs], cfg.l_min, cfg.l_max)
            view = out[rs.start - r0:rs.stop - r0, cs.start - c0:cs.stop - c0]
            view[part <= cfg.free_threshold] = FREE
            view[part >= cfg.occ_threshold] = OCCUPIED
        return Crop(out, (self.origin[0] + c0 * res, self.origin[1] + r0 * res), res)


def _scan_masks(scan, pose, origin, size: int, res: float, no_return_m: float, cap_m: float):
    """(free, occupied) boolean masks of one scan over a size x size grid at ``origin``:
    the LPM's update (perception.lpm.LocalPerceptualModel.update), beams followed at most cap_m."""
    ranges = np.asarray(scan.ranges, dtype=float)
    hit = np.isfinite(ranges) & (ranges < min(scan.max_range, cap_m)) & (ranges > 0)
    free_len = np.where(hit, ranges, min(scan.max_range, no_return_m, cap_m))
    free_len = np.where(np.isfinite(free_len), free_len, 0.0)
    fan_len = np.where(hit, np.maximum(free_len - 0.5 * res, 0.0), free_len)
    angles = pose.theta + np.asarray(scan.angles, dtype=float)
    dirs = np.stack([np.cos(angles), np.sin(angles)], axis=-1)
    free = np.zeros((size, size), dtype=np.uint8)
    if len(ranges):
        poly = np.vstack([[pose.x, pose.y], np.array([pose.x, pose.y]) + fan_len[:, None] * dirs])
        shift = 4
        pts = np.round(np.stack([(poly[:, 0] - origin[0]) / res, (poly[:, 1] - origin[1]) / res], axis=1)
                       * (1 << shift)).astype(np.int32)
        cv2.fillPoly(free, [pts.reshape(-1, 1, 2)], 1, lineType=cv2.LINE_8, shift=shift)
    occ = np.zeros((size, size), dtype=bool)
    if hit.any():
        ends = np.array([pose.x, pose.y]) + ranges[hit, None] * dirs[hit]
        col = np.floor((ends[:, 0] - origin[0]) / res).astype(np.int64)
        row = np.floor((ends[:, 1] - origin[1]) / res).astype(np.int64)
        inside = (row >= 0) & (row < size) & (col >= 0) & (col < size)
        occ[row[inside], col[inside]] = True
    return free.astype(bool) & ~occ, occ
