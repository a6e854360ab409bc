"""Plane geometry for the simulator: poses, wall segments, free-space unions, rays.

Walls are stored as an ``(N, 4)`` float array of segments ``x1, y1, x2, y2`` in
metres. Built-in worlds describe their *free space* as a union of convex
polygons (corridor rectangles, a polygonal atrium, alcoves); the walls are the
boundary of that union (:func:`union_boundary`).

Ray casting (:func:`cast_rays`) is one vectorised numpy pass: each candidate
segment is paired only with the beams inside its angular extent, seen from
the sensor, and all pairs are intersected at once.
"""
from __future__ import annotations

import math
from typing import Iterable, NamedTuple, Sequence

import numpy as np

from perception.angles import TAU, wrap_angle


class Pose(NamedTuple):
    """A planar pose: position in metres, heading in radians CCW from +x."""

    x: float
    y: float
    theta: float


def as_segments(segments: Iterable[Sequence[float]] | np.ndarray) -> np.ndarray:
    """Segments as a contiguous ``(N, 4)`` float array (an empty input gives shape (0, 4))."""
    arr = np.asarray(segments, dtype=float)
    if arr.size == 0:
        return np.zeros((0, 4))
    return np.ascontiguousarray(arr.reshape(-1, 4))


def rectangle(x0: float, y0: float, x1: float, y1: float) -> np.ndarray:
    """The axis-aligned rectangle [x0, x1] x [y0, y1] as a CCW polygon."""
    xa, xb = min(x0, x1), max(x0, x1)
    ya, yb = min(y0, y1), max(y0, y1)
    return np.array([[xa, ya], [xb, ya], [xb, yb], [xa, yb]], dtype=float)


def regular_polygon(cx: float, cy: float, radius: float, sides: int = 48) -> np.ndarray:
    """A regular polygon (a round room) with ``sides`` vertices, CCW."""
    a = np.arange(sides) * TAU / sides
    return np.stack([cx + radius * np.cos(a), cy + radius * np.sin(a)], axis=1)


def polygon_edges(poly: np.ndarray) -> np.ndarray:
    """The closed outline of a polygon as segments."""
    poly = np.asarray(poly, dtype=float)
    return np.concatenate([poly, np.roll(poly, -1, axis=0)], axis=1)


def _ccw(poly: np.ndarray) -> np.ndarray:
    x, y = poly[:, 0], poly[:, 1]
    area = 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))
    return poly if area > 0 else poly[::-1].copy()


def _inside_interval(p: np.ndarray, q: np.ndarray, poly: np.ndarray, eps: float) -> tuple[float, float] | None:
    """The parameter interval of segment p->q strictly inside a convex CCW polygon
    (Cyrus-Beck clipping against the polygon shrunk by ``eps``), or None."""
    t0, t1 = 0.0, 1.0
    d = q - p
    n = len(poly)
    for i in range(n):
        a, b = poly[i], poly[(i + 1) % n]
        e = b - a
        # inward normal of a CCW edge
        normal = np.array([-e[1], e[0]]) / math.hypot(e[0], e[1])
        num = float(normal @ (p - a)) - eps       # >0 means inside this half-plane
        den = float(normal @ d)
        if abs(den) < 1e-15:
            if num <= 0:
                return None
            continue
        t = -num / den
        if den > 0:
            t0 = max(t0, t)
        else:
            t1 = min(t1, t)
        if t0 >= t1:
            return None
    return (t0, t1)


def union_boundary(polygons: Sequence[np.ndarray], eps: float = 1e-6, min_length: float = 1e-4) -> np.ndarray:
    """Walls bounding the union of convex polygons (free space).

    Every polygon edge is kept except the parts strictly inside another polygon.
    Edges that touch another polygon only along its boundary are kept, so pieces
    of free space must overlap (not merely abut) to be joined.
    """
    polys = [_ccw(np.asarray(p, dtype=float)) for p in polygons]
    boxes = [(p[:, 0].min(), p[:, 1].min(), p[:, 0].max(), p[:, 1].max()) for p in polys]
    out: list[tuple[float, float, float, float]] = []
    for i, poly in enumerate(polys):
        for seg in polygon_edges(poly):
            p, q = seg[:2], seg[2:]
            sx0, sx1 = sorted((p[0], q[0]))
            sy0, sy1 = sorted((p[1], q[1]))
            cuts: list[tuple[float, float]] = []
            for j, other in enumerate(polys):
                if j == i:
                    continue
                bx0, by0, bx1, by1 = boxes[j]
                if sx1 < bx0 or sx0 > bx1 or sy1 < by0 or sy0 > by1:
                    continue
                # strictly inside (by eps) decides; the cut itself is exact
                if _inside_interval(p, q, other, eps) is not None:
                    iv = _inside_interval(p, q, other, 0.0)
                    if iv is not None:
                        cuts.append(iv)
            cuts.sort()
            t = 0.0
            length = math.hypot(*(q - p))
            for a, b in cuts + [(1.0, 1.0)]:
                if a > t and (a - t) * length > min_length:
                    s, e = p + t * (q - p), p + a * (q - p)
                    out.append((s[0], s[1], e[0], e[1]))
                t = max(t, b)
    return as_segments(out)


def point_segment_distance(points: np.ndarray, segments: np.ndarray) -> np.ndarray:
    """Distance from each point ``(P, 2)`` to its nearest segment: shape ``(P,)``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    segs = as_segments(segments)
    if len(segs) == 0:
        return np.full(len(pts), np.inf)
    a = segs[None, :, :2]
    e = segs[None, :, 2:] - a
    w = pts[:, None, :] - a
    ee = np.maximum(np.sum(e * e, axis=2), 1e-18)
    t = np.clip(np.sum(w * e, axis=2) / ee, 0.0, 1.0)
    d = w - t[..., None] * e
    return np.sqrt(np.min(np.sum(d * d, axis=2), axis=1))


def cast_rays(origin: Sequence[float], angles: np.ndarray, segments: np.ndarray,
              max_range: float = np.inf) -> np.ndarray:
    """Range to the first wall along each ray (world-frame ``angles``); ``inf`` when
    no wall is hit within ``max_range``. Brute force over all segment/ray pairs:
    the reference for :func:`cast_fan`, and used for a handful of probe rays."""
    ox, oy = float(origin[0]), float(origin[1])
    segs = as_segments(segments)
    angles = np.asarray(angles, dtype=float).ravel()
    if len(segs) == 0:
        return np.full(len(angles), np.inf)
    dx, dy = np.cos(angles)[:, None], np.sin(angles)[:, None]
    px, py = segs[:, 0] - ox, segs[:, 1] - oy
    ex, ey = segs[:, 2] - segs[:, 0], segs[:, 3] - segs[:, 1]
    den = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (px * ey - py * ex) / den
        u = (px * dy - py * dx) / den
    ok = (np.abs(den) > 1e-12) & (t > 1e-9) & (u >= -1e-9) & (u <= 1 + 1e-9)
    r = np.where(ok, t, np.inf).min(axis=1)
    r[r > max_range] = np.inf
    return r


def cast_fan(origin: Sequence[float], start: float, step: float, count: int,
             segments: np.ndarray, max_range: float) -> np.ndarray:
    """Ranges of ``count`` beams at world angles ``start + k * step`` (``step`` > 0).

    Each segment is tested only against the beams inside its angular extent as
    seen from ``origin``, so the work grows with beams times the number of walls
    a beam crosses, not beams times walls. Returns ``inf`` for no hit within
    ``max_range``.
    """
    ox, oy = float(origin[0]), float(origin[1])
    segs = as_segments(segments)
    ranges = np.full(count, np.inf)
    if len(segs) == 0 or count == 0:
        return ranges
    x1, y1 = segs[:, 0] - ox, segs[:, 1] - oy
    x2, y2 = segs[:, 2] - ox, segs[:, 3] - oy
    a1 = np.arctan2(y1, x1)
    span = wrap_angle(np.arctan2(y2, x2) - a1)     # signed, [-pi, pi)
    lo = np.where(span >= 0, a1, a1 + span)
    lo = (lo - start) % TAU
    width = np.abs(span)
    full = int(round(TAU / step))
    wraps = abs(full * step - TAU) < 1e-9 and full <= count + 1     # a full circle of beams
    if not wraps:                       # partial field of view: the arc may also sit one turn lower
        lo = np.concatenate([lo, lo - TAU])
        width = np.concatenate([width, width])
    seg = np.arange(len(segs)) if wraps else np.tile(np.arange(len(segs)), 2)
    k0 = np.floor(lo / step).astype(np.int64)                        # one beam of margin below
    k1 = np.floor((lo + width) / step).astype(np.int64) + 1          # and above
    k0 = np.maximum(k0, -1) if not wraps else k0
    k1 = np.minimum(k1, count) if not wraps else k1
    n = np.maximum(k1 - k0 + 1, 0)
    idx = np.repeat(seg, n)
    offs = np.arange(int(n.sum())) - np.repeat(np.cumsum(n) - n, n)
    k = np.repeat(k0, n) + offs
    if wraps:
        k %= full
    keep = (k >= 0) & (k < count)
    k, idx = k[keep], idx[keep]
    if len(k) == 0:
        return ranges
    ok, t, _ = beam_crossings(start + k * step, x1[idx], y1[idx], x2[idx], y2[idx], max_range)
    np.minimum.at(ranges, k[ok], t[ok])
    return ranges


def beam_crossings(ang: np.ndarray, x1: np.ndarray, y1: np.ndarray, x2: np.ndarray, y2: np.ndarray,
                   max_range: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Where beams from the origin at angles ``ang`` (radians) cross the
    segments (x1, y1)-(x2, y2) (metres, one segment per beam): which beams hit
    within ``max_range``, the range ``t`` along each beam and the position
    ``u`` (0..1) along each segment."""
    dx, dy = np.cos(ang), np.sin(ang)
    ex, ey = x2 - x1, y2 - y1
    den = dx * ey - dy * ex
    with np.errstate(divide="ignore", invalid="ignore"):
        t = (x1 * ey - y1 * ex) / den
        u = (x1 * dy - y1 * dx) / den
    ok = (np.abs(den) > 1e-12) & (t > 1e-9) & (u >= -1e-9) & (u <= 1 + 1e-9) & (t <= max_range)
    return ok, t, u


class SegmentIndex:
    """A uniform grid over wall segments, for the walls near a point.

    ``near(x, y, radius)`` returns the indices of segments that may lie within
    ``radius`` of the point (a superset, by grid cells); results are cached per
    cell, so a robot driving around costs one dictionary look-up per scan.
    """

    #: A segment spanning more grid cells than this is kept in a list of long
    #: segments that every query returns, so that building the index costs at
    #: most this many cells per segment, whatever its coordinates.
    MAX_CELLS_PER_SEGMENT = 4096

    def __init__(self, segments: np.ndarray, cell: float = 4.0):
        self.segments = as_segments(segments)
        self.cell = float(cell)
        self._cache: dict[tuple[int, int, float], np.ndarray] = {}
        self._long = np.zeros(0, dtype=np.int64)
        if len(self.segments) == 0:
            self._cells: dict[tuple[int, int], np.ndarray] = {}
            return
        s = self.segments
        with np.errstate(invalid="ignore", over="ignore"):
            lo = np.floor(np.minimum(s[:, :2], s[:, 2:]) / cell)
            hi = np.floor(np.maximum(s[:, :2], s[:, 2:]) / cell)
            span = (hi - lo + 1).prod(axis=1)
        small = np.isfinite(span) & (span <= self.MAX_CELLS_PER_SEGMENT)
        self._long = np.flatnonzero(~small)
        cells: dict[tuple[int, int], list[int]] = {}
        for i in np.flatnonzero(small):
            for gx in range(int(lo[i, 0]), int(hi[i, 0]) + 1):
                for gy in range(int(lo[i, 1]), int(hi[i, 1]) + 1):
                    cells.setdefault((gx, gy), []).append(int(i))
        self._cells = {k: np.array(v, dtype=np.int64) for k, v in cells.items()}

    def near(self, x: float, y: float, radius: float) -> np.ndarray:
        gx, gy = int(math.floor(x / self.cell)), int(math.floor(y / self.cell))
        key = (gx, gy, radius)
        hit = self._cache.get(key)
        if hit is not None:
            return hit
        reach = int(math.ceil(radius / self.cell)) + 1 if math.isfinite(radius) else 10 ** 6
        if not math.isfinite(radius) or reach > 4096:
            hit = np.arange(len(self.segments))
        else:
            parts = [v for (cx, cy), v in self._cells.items()
                     if abs(cx - gx) <= reach and abs(cy - gy) <= reach] + [self._long]
            hit = np.unique(np.concatenate(parts))
        if len(self._cache) > 4096:
            self._cache.clear()
        self._cache[key] = hit
        return hit
