"""Openings of one range scan: free beams, routes, the node type and where the node lies.

After paper 001 (Shi & Hong, cooperative exploration with free beams and
SIFT features), section 2 "Building a topological map online with BCM"; the
detection of nodes along a run on top of this is :mod:`perception.freebeam`.

* A *free beam* is a laser beam that reaches the sensor's maximum range: it
  "doesn't comprise an obstacle"; every other beam is a *blocked* beam.
  Contiguous runs of free beams are the *openings* ("free beams" in the
  paper's own counting, one per passable route): circular runs for a
  360-degree scan, runs shorter than a configurable number of beams (or
  narrower than the robot) are dropped (:func:`find_openings`).
* Sec. 2 "Node definition and classification": a node's type is its number
  of openings (:class:`NodeType`): I (one), II (two), III (three or more).
* Sec. 2 "Node localization": the direction of each opening (the route it
  leads to) comes from its neighbouring blocked beams: points on the left
  obstacle are paired with their closest points on the right obstacle's
  edge, and the route runs perpendicular to the chords of these pairs. The
  node lies where the routes' lines cross (:func:`locate_node`).

Frames and units: a scan is numpy arrays of ranges (metres) and beam angles
(radians, counter-clockwise, robot frame, strictly increasing); a reading
``>= max_range`` or not finite (inf, nan) is a free beam. Opening directions
are radians in [-pi, pi), robot frame. Everything is deterministic.
"""
from __future__ import annotations

import math
from enum import IntEnum
from typing import NamedTuple, Sequence

import numpy as np

from perception.angles import TAU, angle_diff, wrap_angle


# ------------------------------------------------------------------ value types
class NodeType(IntEnum):
    """Node type by the number of openings (paper 001, sec. 2 "Node definition")."""

    NONE = 0  # no opening: the robot is enclosed, or every opening was too narrow
    I = 1     # one opening: a dead end
    II = 2    # two openings: a corner or a corridor
    III = 3   # three or more openings: a junction


class FreeBeamConfig(NamedTuple):
    """How one scan is cut into openings.

    min_beams: an opening needs at least this many consecutive free beams.
    min_gap_m: and at least this distance (metres) between the two blocked
        beam end points that bound it (the robot must fit through); openings
        bounded on one side only (scan edge) are not tested.
    side_beams: blocked beams used on each side of an opening to find its
        direction (paper 001, sec. 2 "Node localization").
    """

    min_beams: int = 3
    min_gap_m: float = 0.0
    side_beams: int = 6


class Opening(NamedTuple):
    """One opening: a maximal run of free beams (indices into the scan).

    first, last: the first and last free beam, counter-clockwise (for a
        circular scan the run may wrap, so ``last < first`` is possible).
    beams: number of free beams in the run.
    width: angular width of the run, radians.
    bisector: the middle direction of the free beams, radians [-pi, pi).
    direction: the direction of the route, from the neighbouring blocked
        beams, radians [-pi, pi); the bisector when a side is unknown.
    gap: metres between the blocked end points next to the run (inf when the
        run is bounded on fewer than two sides).
    anchor: a point (x, y) on the route's axis, metres, robot frame: the
        middle of the bounding chord (the bisector's end at max range when
        unbounded).
    bounded: blocked beams on both sides (the direction is then measured).
    """

    first: int
    last: int
    beams: int
    width: float
    bisector: float
    direction: float
    gap: float
    anchor: tuple[float, float]
    bounded: bool


class ScanOpenings(NamedTuple):
    """What one scan says about free beams.

    openings: counter-clockwise from the first beam.
    free_beams: number of free readings (all runs, even those dropped).
    circular: the scan covers 360 degrees (runs wrap around).
    node_type: from the number of openings.
    location: (x, y) metres, robot frame: where a node here would lie
        (:func:`locate_node`); ``None`` when there is no opening.
    """

    openings: tuple[Opening, ...]
    free_beams: int
    circular: bool
    node_type: NodeType
    location: tuple[float, float] | None

    @property
    def free_beam_sum(self) -> int:
        """Sum_t of the paper: the number of openings."""
        return len(self.openings)


# ---------------------------------------------------------------- one scan
def _check_scan(ranges: np.ndarray, angles: np.ndarray, max_range: float) -> tuple[np.ndarray, np.ndarray]:
    """Ranges and angles as float arrays, after checking shapes, order and max range."""
    ranges = np.asarray(ranges, dtype=float)
    angles = np.asarray(angles, dtype=float)
    if ranges.ndim != 1 or angles.shape != ranges.shape:
        raise ValueError(f"ranges and angles must be 1-D arrays of one length, got shapes "
                         f"{ranges.shape} and {angles.shape}")
    if ranges.size < 2:
        raise ValueError(f"a scan needs at least 2 beams, got {ranges.size}")
    if not np.all(np.isfinite(angles)) or np.any(np.diff(angles) <= 0.0):
        raise ValueError("beam angles must be finite and strictly increasing (counter-clockwise)")
    if angles[-1] - angles[0] >= TAU:
        raise ValueError(f"beam angles span {angles[-1] - angles[0]:.4f} rad, more than a full turn")
    if not (math.isfinite(max_range) and max_range > 0.0):
        raise ValueError(f"max_range must be a positive number of metres, got {max_range}")
    if np.any(ranges[np.isfinite(ranges)] < 0.0):
        raise ValueError("ranges must not be negative")
    return ranges, angles


def free_beam_mask(ranges: np.ndarray, max_range: float) -> np.ndarray:
    """True for every free beam: a reading at or beyond max range, or no finite reading."""
    ranges = np.asarray(ranges, dtype=float)
    with np.errstate(invalid="ignore"):
        return ~np.isfinite(ranges) | (ranges >= max_range)


def is_circular(angles: np.ndarray) -> bool:
    """Whether evenly spaced beams cover the full circle (the last beam neighbours the first)."""
    step = float(np.median(np.diff(angles)))
    return (angles[-1] - angles[0]) + 1.5 * step >= TAU


def free_runs(free: np.ndarray, circular: bool) -> list[tuple[int, int]]:
    """Maximal runs of True as (first index, length); a run may wrap when circular.

    An all-free circular scan is one run starting at beam 0.
    """
    n = len(free)
    if free.all():
        return [(0, n)]
    padded = np.concatenate(([False], free, [False])).astype(np.int8)
    edges = np.diff(padded)
    starts = np.flatnonzero(edges == 1)
    ends = np.flatnonzero(edges == -1)
    runs = [(int(s), int(e - s)) for s, e in zip(starts, ends)]
    if circular and len(runs) > 1 and free[0] and free[-1]:
        first_start, first_len = runs.pop(0)
        last_start, last_len = runs.pop()
        runs.append((last_start, last_len + first_len))
    return runs


def _end_points(ranges: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """End points (x, y) of blocked beams in the robot frame, metres."""
    return np.column_stack((ranges * np.cos(angles), ranges * np.sin(angles)))


def _side_indices(start: int, step: int, free: np.ndarray, circular: bool, count: int) -> list[int]:
    """Up to ``count`` consecutive blocked beams from ``start`` going by ``step`` (+1 or -1)."""
    n = len(free)
    out: list[int] = []
    i = start
    while len(out) < count:
        if not circular and not 0 <= i < n:
            break
        i %= n
        if free[i] or (out and i == out[0]):
            break
        out.append(i)
        i += step
    return out


def _closest_on_polyline(point: np.ndarray, polyline: np.ndarray) -> tuple[np.ndarray, bool]:
    """Closest point of a polyline to ``point``, and whether it lies strictly inside the
    polyline (a perpendicular foot, not clamped to one of its two end points)."""
    if len(polyline) == 1:
        return polyline[0], False
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    denom = np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-18)
    t = np.clip(np.einsum("ij,ij->i", point - a, ab) / denom, 0.0, 1.0)
    feet = a + t[:, None] * ab
    k = int(np.argmin(np.einsum("ij,ij->i", feet - point, feet - point)))
    at_end = (k == 0 and t[k] <= 0.0) or (k == len(t) - 1 and t[k] >= 1.0)
    return feet[k], not at_end


def _route_direction(right: np.ndarray, left: np.ndarray, bisector: float) -> float:
    """Route direction from the blocked points on its right and left (paper 001, sec. 2
    "Node localization"): each point is paired with its closest point on the other
    side's edge (the polyline through that side's points, a local edge fit); the
    route is perpendicular to the chords right -> left, pointing away from the robot.
    Only pairs whose closest point is a perpendicular foot are used; when there are
    none, the chord between the two blocked beams next to the opening decides.
    """
    chords = []
    for point in left:
        foot, inside = _closest_on_polyline(point, right)
        if inside:
            chords.append(point - foot)
    for point in right:
        foot, inside = _closest_on_polyline(point, left)
        if inside:
            chords.append(foot - point)
    if not chords:
        chords = [left[0] - right[0]]
    normals = np.array([(c[1], -c[0]) for c in chords], dtype=float)
    lengths = np.linalg.norm(normals, axis=1)
    normals = normals[lengths > 1e-12] / lengths[lengths > 1e-12, None]
    if len(normals) == 0:
        return bisector
    mean = normals.sum(axis=0)
    direction = math.atan2(mean[1], mean[0])
    if angle_diff(direction, bisector) > math.pi / 2:
        direction = wrap_angle(direction + math.pi)
    return wrap_angle(direction)


def _bisector(angles: np.ndarray, indices: np.ndarray) -> float:
    """Middle direction of a run of beams (circular mean, robust to wrapping)."""
    a = angles[indices]
    return wrap_angle(math.atan2(float(np.sin(a).sum()), float(np.cos(a).sum())))


def _make_opening(first: int, length: int, ranges: np.ndarray, angles: np.ndarray,
                  free: np.ndarray, circular: bool, max_range: float,
                  config: FreeBeamConfig) -> Opening:
    """The opening of one run of free beams, with its direction and gap."""
    n = len(free)
    last = (first + length - 1) % n
    indices = (first + np.arange(length)) % n
    step = TAU / n if circular else float(np.median(np.diff(angles)))
    width = length * step
    if length == n:  # nothing blocked at all
        bis = 0.0 if circular else _bisector(angles, indices)
        return Opening(first, last, length, width, bis, bis, math.inf,
                       (max_range * math.cos(bis), max_range * math.sin(bis)), False)
    bis = _bisector(angles, indices) if width < math.pi else \
        wrap_angle(float(angles[first]) + width / 2.0)
    right_idx = _side_indices(first - 1, -1, free, circular, config.side_beams)
    left_idx = _side_indices(last + 1, +1, free, circular, config.side_beams)
    if not right_idx or not left_idx:
        return Opening(first, last, length, width, bis, bis, math.inf,
                       (max_range * math.cos(bis), max_range * math.sin(bis)), False)
    right = _end_points(ranges[right_idx], angles[right_idx])
    left = _end_points(ranges[left_idx], angles[left_idx])
    gap = float(np.linalg.norm(left[0] - right[0]))
    anchor = (left[0] + right[0]) / 2.0
    direction = _route_direction(right, left, bis)
    return Opening(first, last, length, width, bis, direction, gap,
                   (float(anchor[0]), float(anchor[1])), True)


def node_type_of(openings: int) -> NodeType:
    """Node type for a number of openings (paper 001, sec. 2 "Node definition")."""
    if openings < 0:
        raise ValueError(f"a number of openings cannot be negative, got {openings}")
    return NodeType(min(openings, 3))


def find_openings(ranges: np.ndarray, angles: np.ndarray, max_range: float,
                  config: FreeBeamConfig = FreeBeamConfig()) -> ScanOpenings:
    """Free beams of one scan grouped into openings, with their directions and the node type."""
    if config.min_beams < 1 or config.side_beams < 1 or config.min_gap_m < 0.0:
        raise ValueError(f"bad FreeBeamConfig {config}: min_beams and side_beams must be >= 1, "
                         f"min_gap_m >= 0")
    ranges, angles = _check_scan(ranges, angles, max_range)
    free = free_beam_mask(ranges, max_range)
    circular = is_circular(angles)
    openings = []
    for first, length in free_runs(free, circular):
        if length < config.min_beams:
            continue
        opening = _make_opening(first, length, ranges, angles, free, circular, max_range, config)
        if opening.bounded and opening.gap < config.min_gap_m:
            continue
        openings.append(opening)
    openings.sort(key=lambda o: o.first)
    blocked = _end_points(ranges[~free], angles[~free])
    location = locate_node(openings, blocked) if openings else None
    return ScanOpenings(tuple(openings), int(free.sum()), circular,
                        node_type_of(len(openings)), location)


# ----------------------------------------------------------- node location
#: Two route lines closer in angle than this (radians) do not locate a node.
MIN_CROSSING_ANGLE = math.radians(20.0)


def _line_crossing(p: np.ndarray, u: np.ndarray, q: np.ndarray, v: np.ndarray) -> np.ndarray | None:
    """Where the line p + s u meets the line q + t v (None when parallel)."""
    den = u[0] * v[1] - u[1] * v[0]
    if abs(den) < 1e-12:
        return None
    s = ((q[0] - p[0]) * v[1] - (q[1] - p[1]) * v[0]) / den
    return p + s * u


def locate_node(openings: Sequence[Opening], blocked_points: np.ndarray) -> tuple[float, float]:
    """Node position (x, y), metres, robot frame (paper 001, sec. 2 "Node localization").

    Each opening's route is the line through its anchor along its direction;
    the node is the mean of the crossings of every two routes at least
    :data:`MIN_CROSSING_ANGLE` apart, each weighted by their angle. With one
    opening, or no such pair (a straight corridor), it is the centroid of the
    blocked beams' end points (the paper's rule for type I); with no blocked
    beam at all, the robot's own position.
    """
    crossings, weights = [], []
    for i in range(len(openings)):
        for j in range(i + 1, len(openings)):
            a, b = openings[i], openings[j]
            angle = angle_diff(a.direction, b.direction)
            angle = min(angle, math.pi - angle)  # lines, not rays
            if angle < MIN_CROSSING_ANGLE:
                continue
            point = _line_crossing(np.array(a.anchor), np.array([math.cos(a.direction), math.sin(a.direction)]),
                                   np.array(b.anchor), np.array([math.cos(b.direction), math.sin(b.direction)]))
            if point is not None:
                crossings.append(point)
                weights.append(angle)
    if crossings:
        mean = np.average(np.array(crossings), axis=0, weights=np.array(weights))
        return float(mean[0]), float(mean[1])
    if len(blocked_points):
        mean = np.asarray(blocked_points, dtype=float).mean(axis=0)
        return float(mean[0]), float(mean[1])
    return 0.0, 0.0

