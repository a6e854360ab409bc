"""Walking a grid: the cell <-> world frame, rays to the nearest obstacle, a path's clearance.

Small geometric steps shared by gateways, places, passes and stars (grid
convention as perception.lpm: row grows with y, col with x; headings are
radians counter-clockwise from +x; lengths in metres unless said cells).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.skeleton import SkeletonGraph


class GridFrame(NamedTuple):
    """Where grid cell (0, 0)'s lower-left corner lies (metres) and the cell size."""

    origin: tuple[float, float]
    resolution: float

    def to_world(self, rc) -> tuple[float, float]:
        return (self.origin[0] + (float(rc[1]) + 0.5) * self.resolution,
                self.origin[1] + (float(rc[0]) + 0.5) * self.resolution)

    def to_cell(self, xy) -> np.ndarray:
        return np.array([(xy[1] - self.origin[1]) / self.resolution - 0.5,
                         (xy[0] - self.origin[0]) / self.resolution - 0.5])


def clearance_profile(graph: SkeletonGraph, path: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(clearance in metres, arc length in metres) at each cell of a path."""
    clear = graph.clearance_m[path[:, 0], path[:, 1]]
    steps = np.hypot(*np.diff(path, axis=0).T) if len(path) > 1 else np.zeros(0)
    arc = np.concatenate([[0.0], np.cumsum(steps)]) * graph.resolution
    return clear, arc


def smooth(values: np.ndarray, cells: int) -> np.ndarray:
    """A running mean of ``cells`` values, the ends padded with their edge values."""
    if cells <= 1 or len(values) < 3:
        return values
    k = np.ones(cells) / cells
    padded = np.pad(values, (cells // 2, cells - 1 - cells // 2), mode="edge")
    return np.convolve(padded, k, mode="valid")


def path_heading(path: np.ndarray, i: int, half_cells: int) -> float:
    """Heading (radians) of the path at cell i, pointing towards increasing index."""
    lo = max(0, i - half_cells)
    hi = min(len(path) - 1, i + half_cells)
    if hi == lo:
        return 0.0
    d = path[hi] - path[lo]
    return math.atan2(float(d[0]), float(d[1]))


def ray_cells(shape: tuple[int, ...], start_rc, heading: float,
              t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The cells (rows, cols) at ``t`` cells from ``start_rc`` along ``heading``,
    rounded, up to the first that leaves a grid of ``shape`` (not included)."""
    ri = np.round(start_rc[0] + t * math.sin(heading)).astype(int)
    ci = np.round(start_rc[1] + t * math.cos(heading)).astype(int)
    inside = (ri >= 0) & (ri < shape[0]) & (ci >= 0) & (ci < shape[1])
    if not inside.all():
        stop = int(np.argmin(inside))
        ri, ci = ri[:stop], ci[:stop]
    return ri, ci


def ray_to_obstacle(occupied: np.ndarray, start_rc, heading: float, max_cells: float) -> tuple[np.ndarray, bool]:
    """March from a cell along a heading; (last cell reached, True if it is an obstacle)."""
    ri, ci = ray_cells(occupied.shape, start_rc, heading, np.arange(0.0, max_cells, 0.5))
    hits = occupied[ri, ci] if len(ri) else np.zeros(0, bool)
    if hits.any():
        k = int(np.argmax(hits))
        return np.array([ri[k], ci[k]]), True
    if len(ri):
        return np.array([ri[-1], ci[-1]]), False
    return np.asarray(start_rc, dtype=int), False


def first_outside(inside: np.ndarray, start_rc, heading: float, t: np.ndarray) -> int:
    """The index of the first of the cells at ``t`` (ascending, in cells) from
    ``start_rc`` along ``heading`` that is off the grid or not in ``inside``
    (a boolean grid); ``len(t)`` when every one is in it."""
    ri, ci = ray_cells(inside.shape, start_rc, heading, t)
    ok = inside[ri, ci]
    return len(ok) if ok.all() else int(np.argmin(ok))


def touches_unknown(graph: SkeletonGraph, rc, clearance: float) -> bool:
    """Is a frontier near this cell (see SkeletonGraph.near_frontier)?"""
    return graph.near_frontier(rc, clearance)
