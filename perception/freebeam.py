"""Free-beam nodes: openings of one range scan, node types, and node detection along a run.

After paper 001 (Shi & Hong, cooperative exploration with free beams and
SIFT features), section 2 "Building a topological map online with BCM":

* A *free beam* is a laser beam that reaches the sensor's maximum range: it
  "doesn't comprise an obstacle"; every other beam is a *blocked* beam.
  Contiguous runs of free beams are the *openings* ("free beams" in the
  paper's own counting, one per passable route): circular runs for a
  360-degree scan, runs shorter than a configurable number of beams (or
  narrower than the robot) are dropped.
* Sec. 2 "Node definition and classification": a node's type is its number
  of openings: I (one: a dead end, or the inside of a narrow space), II (two:
  a corner or a corridor), III (three or more: a junction).
* Sec. 2 "Free beams' variation and the node's detection": a node region is
  a stretch of the run where the sum of openings Sum_t is steady. Sum_t = 1
  gives a type I node; Sum_t = 2 a type II node only if the angle theta_t
  between the two openings is below theta_th (a corner, not a straight
  corridor) or its variation exceeds theta'_th (0.3 rad in the paper);
  Sum_t >= 3 a type III node.
* Sec. 2 "Node localization": the direction of each opening (the route it
  leads to) comes from its neighbouring blocked beams: points on the left
  obstacle are paired with their closest points on the right obstacle's
  edge (the paper's iterative-closest-point pairs refined by local edge
  fitting), and the route runs perpendicular to the chords of these pairs.
  The node lies where the routes' lines cross (pairs of nearly parallel
  routes ignored, the others weighted by their angle); a type I node is the
  centroid of the blocked beams' end points.

Frames and units: a scan is numpy arrays of ranges (metres) and beam angles
(radians, counter-clockwise, robot frame, strictly increasing); a reading
``>= max_range`` or not finite (inf, nan) is a free beam. Opening directions
are radians in (-pi, pi], robot frame; detected nodes are in the frame of the
poses fed to the detector. Everything is deterministic.
"""
from __future__ import annotations

import math
from enum import IntEnum
from typing import Iterable, NamedTuple, Sequence

import numpy as np

TWO_PI = 2.0 * math.pi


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
    bisector: the middle direction of the free beams, radians (-pi, pi].
    direction: the direction of the route, from the neighbouring blocked
        beams, radians (-pi, pi]; the bisector when a side is unknown.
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
def wrap_angle(angle: float) -> float:
    """An angle in radians wrapped into (-pi, pi]."""
    wrapped = math.fmod(angle + math.pi, TWO_PI)
    if wrapped <= 0.0:
        wrapped += TWO_PI
    return wrapped - math.pi


def angle_between(a: float, b: float) -> float:
    """Unsigned angle between two directions, radians in [0, pi]."""
    return abs(wrap_angle(a - b))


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
    if angles[-1] - angles[0] >= TWO_PI:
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
    return (angles[-1] - angles[0]) + 1.5 * step >= TWO_PI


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
    if angle_between(direction, bisector) > math.pi / 2:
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
    step = TWO_PI / n if circular else float(np.median(np.diff(angles)))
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
            angle = angle_between(a.direction, b.direction)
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


# ------------------------------------------------------------ node detection
class DetectorConfig(NamedTuple):
    """When a stretch of scans is a node region (paper 001, sec. 2 "Free beams' variation").

    window: scans a steady stretch needs before it is a node region.
    tolerance: scans that disagree with the stretch (a glitch, e.g. one noisy
        reading) are bridged when at most this many come in a row.
    corner_angle: theta_th, radians: two openings closer than this make a
        corner (type II node); a straight corridor's openings are about pi apart.
    angle_variation: theta'_th, radians: a change of the angle between the two
        openings from one scan to the next larger than this also makes a type
        II node (the paper's 0.3 rad).
    dead_end_m: an addition to the paper's rules, off when None: a type I
        region is a node only if somewhere in it the beam opposite the
        opening hits a wall within this many metres, and the node is taken
        from that scan. Without it, any corridor whose far end is within the
        sensor's range looks like a dead end (e.g. the approach to an L
        corner), as Sum_t = 1 alone says "there might be a type I node".
    scan: how each scan is cut into openings.
    """

    window: int = 5
    tolerance: int = 1
    corner_angle: float = math.radians(150.0)
    angle_variation: float = 0.3
    dead_end_m: float | None = None
    scan: FreeBeamConfig = FreeBeamConfig()


class FreeBeamNode(NamedTuple):
    """A node found along a run, in the frame of the poses.

    node_type: I, II or III.
    position: (x, y) metres, located from the middle scan of the region (see
        DetectorConfig.dead_end_m for type I).
    directions: world-frame direction (radians) of every opening there.
    pose: (x, y, theta) of the robot at that middle scan.
    scan_index: index of the middle scan; first_scan, last_scan: the region.
    """

    node_type: NodeType
    position: tuple[float, float]
    directions: tuple[float, ...]
    pose: tuple[float, float, float]
    scan_index: int
    first_scan: int
    last_scan: int


class _Reading(NamedTuple):
    """One scan as the detector keeps it."""

    index: int
    back_range: float  # metres to the wall opposite the single opening (inf unless Sum_t == 1)
    key: int  # min(Sum_t, 3): the steadiness class ("three or more" is one class)
    theta: float | None  # angle between the two openings when Sum_t == 2
    openings: ScanOpenings
    pose: tuple[float, float, float]


def _back_range(ranges: np.ndarray, angles: np.ndarray, max_range: float,
                openings: ScanOpenings) -> float:
    """Metres to the wall straight opposite the only opening (inf unless exactly one,
    or when that beam is free or outside the scan)."""
    if len(openings.openings) != 1:
        return math.inf
    back = wrap_angle(openings.openings[0].direction + math.pi)
    k = int(np.argmin([angle_between(back, float(a)) for a in np.asarray(angles, dtype=float)]))
    step = float(np.median(np.diff(angles)))
    r = float(np.asarray(ranges, dtype=float)[k])
    if angle_between(back, float(angles[k])) > step or not math.isfinite(r) or r >= max_range:
        return math.inf
    return r


def _pair_angle(openings: ScanOpenings) -> float | None:
    """theta_t: the angle between the two openings, radians (None unless exactly two)."""
    if len(openings.openings) != 2:
        return None
    a, b = openings.openings
    return angle_between(a.direction, b.direction)


class FreeBeamNodeDetector:
    """Detects free-beam nodes from scans along a trajectory (paper 001, sec. 2
    "Free beams' variation and the node's detection").

    Feed scans in order with :meth:`update`; a node is reported when its
    region ends (the steady sum changes), and :meth:`finish` reports a region
    still open at the end of the run. ``sums`` is the Sum_t history.
    """

    def __init__(self, config: DetectorConfig = DetectorConfig()) -> None:
        if config.window < 1 or config.tolerance < 0:
            raise ValueError(f"bad DetectorConfig: window must be >= 1 and tolerance >= 0, got "
                             f"window={config.window}, tolerance={config.tolerance}")
        self.config = config
        self._region: list[_Reading] = []
        self._glitches: list[_Reading] = []
        self._count = 0
        self.sums: list[int] = []

    def update(self, ranges: np.ndarray, angles: np.ndarray, max_range: float,
               pose: Sequence[float]) -> list[FreeBeamNode]:
        """Take one scan taken at ``pose`` (x, y, theta); return the nodes whose region it closed."""
        if len(pose) != 3 or not all(math.isfinite(float(v)) for v in pose):
            raise ValueError(f"pose must be three finite numbers (x, y, theta), got {pose!r}")
        openings = find_openings(ranges, angles, max_range, self.config.scan)
        reading = _Reading(self._count, _back_range(ranges, angles, max_range, openings), min(len(openings.openings), 3), _pair_angle(openings),
                           openings, (float(pose[0]), float(pose[1]), float(pose[2])))
        self._count += 1
        self.sums.append(len(openings.openings))
        return self._take(reading)

    def finish(self) -> list[FreeBeamNode]:
        """End of the run: the nodes of the region still open and of trailing glitches."""
        nodes: list[FreeBeamNode] = []
        while self._region:
            node = self._close()
            pending, self._region, self._glitches = self._glitches, [], []
            nodes += [node] if node else []
            for reading in pending:  # each pass leaves fewer glitches behind
                nodes += self._take(reading)
        return nodes

    def _take(self, reading: _Reading) -> list[FreeBeamNode]:
        """Extend the current region, bridge a glitch, or close the region and start anew."""
        if not self._region:
            self._region.append(reading)
            return []
        if reading.key == self._region[0].key:
            self._region.extend(self._glitches)
            self._glitches = []
            self._region.append(reading)
            return []
        if len(self._glitches) < self.config.tolerance:
            self._glitches.append(reading)
            return []
        node = self._close()
        pending = self._glitches + [reading]
        self._region, self._glitches = [], []
        closed = [node] if node else []
        for r in pending:  # the bridged scans start the next region(s)
            closed += self._take(r)
        return closed

    def _close(self) -> FreeBeamNode | None:
        """The node of the current region, or None when it is not one."""
        # bridged glitches stay out of the region's own readings
        region = [r for r in self._region if r.key == self._region[0].key] if self._region else []
        if len(region) < self.config.window or not self._is_node(region):
            return None
        chosen = region[len(region) // 2]
        if region[0].key == 1 and self.config.dead_end_m is not None:
            chosen = min(region, key=lambda r: (r.back_range, r.index))
            if chosen.back_range > self.config.dead_end_m:
                return None
        return _node_from(chosen, region[0].index, region[-1].index)

    def _is_node(self, region: list[_Reading]) -> bool:
        """The paper's three detection rules, applied to a steady region."""
        key = region[0].key
        if key in (1, 3):
            return True
        if key == 2:
            thetas = [r.theta for r in region if r.theta is not None]
            if min(thetas) < self.config.corner_angle:
                return True
            return any(abs(b - a) > self.config.angle_variation for a, b in zip(thetas, thetas[1:]))
        return False


def _node_from(reading: _Reading, first: int, last: int) -> FreeBeamNode:
    """A node from the scan at the middle of its region, moved into the poses' frame."""
    x, y, theta = reading.pose
    lx, ly = reading.openings.location
    c, s = math.cos(theta), math.sin(theta)
    position = (x + c * lx - s * ly, y + s * lx + c * ly)
    directions = tuple(wrap_angle(theta + o.direction) for o in reading.openings.openings)
    return FreeBeamNode(reading.openings.node_type, position, directions, reading.pose,
                        reading.index, first, last)


def detect_nodes(scans: Iterable[tuple[np.ndarray, np.ndarray, float, Sequence[float]]],
                 config: DetectorConfig = DetectorConfig()) -> list[FreeBeamNode]:
    """All nodes along a run of (ranges, angles, max_range, pose) scans."""
    detector = FreeBeamNodeDetector(config)
    nodes: list[FreeBeamNode] = []
    for ranges, angles, max_range, pose in scans:
        nodes += detector.update(ranges, angles, max_range, pose)
    return nodes + detector.finish()


# ------------------------------------------------------------ command line
def main(argv: Sequence[str] | None = None) -> int:
    """``python -m perception.freebeam LOG [--max-range M] [--limit N]``: free-beam nodes of a
    recorded CARMEN log (FLASER / ROBOTLASER1 lines, plain or ``.gz``).

    Runs :class:`FreeBeamNodeDetector` (default :class:`DetectorConfig`: the paper's rules)
    over the log's scans at their odometry poses, to see what the cooperative-exploration
    seed's place detector makes of real data without the simulator. Prints one line per
    node as its region closes (odometry frame; opening directions in degrees, CCW), then
    a count per type. Returns 0, or 2 on bad input (``input error:`` on stderr).
    """
    import argparse
    import sys

    from perception.carmen import LaserRecord, read_carmen

    def positive(kind):
        def parse(text: str):
            value = kind(text)
            if not value > 0:
                raise argparse.ArgumentTypeError(f"must be positive, got {text}")
            return value
        return parse

    ap = argparse.ArgumentParser(prog="python -m perception.freebeam",
                                 description="Free-beam nodes (types I/II/III, paper 001) along a CARMEN log.")
    ap.add_argument("log", help="CARMEN log file (.log, .clf, optionally .gz)")
    ap.add_argument("--max-range", type=positive(float), default=None, metavar="M",
                    help="free-beam maximum range, metres: a reading >= M is a free beam "
                         "(default: the sensor's maximum range given by the log; never more than it)")
    ap.add_argument("--limit", type=positive(int), default=None, metavar="N", help="stop after N scans")
    args = ap.parse_args(argv)

    detector = FreeBeamNodeDetector()
    times: list[float] = []
    counts = {t: 0 for t in (NodeType.I, NodeType.II, NodeType.III)}

    def report(nodes: list[FreeBeamNode]) -> None:
        for node in nodes:
            k = sum(counts.values())
            counts[node.node_type] += 1
            dirs = " ".join(f"{math.degrees(d):+.0f}" for d in node.directions)
            print(f"node {k:4d}  scan {node.scan_index:5d}  t {times[node.scan_index]:.2f}  "
                  f"type {node.node_type.name:3s}  at ({node.position[0]:+8.2f}, {node.position[1]:+8.2f}) m  "
                  f"openings {dirs} deg")

    try:
        for record in read_carmen(args.log):
            if not isinstance(record, LaserRecord):
                continue
            if args.limit is not None and len(times) >= args.limit:
                break
            scan = record.scan
            max_range = scan.max_range if args.max_range is None else min(args.max_range, scan.max_range)
            times.append(record.timestamp)
            try:
                report(detector.update(scan.ranges, scan.angles, max_range, record.odom))
            except ValueError as exc:
                raise ValueError(f"{args.log}: laser scan {len(times) - 1}: {exc}") from None
            if len(times) % 1000 == 0:
                print(f"... {len(times)} scans, {sum(counts.values())} nodes", file=sys.stderr, flush=True)
        if not times:
            raise ValueError(f"{args.log}: no laser scans (no FLASER or ROBOTLASER1 lines)")
    except (OSError, EOFError, ValueError) as exc:  # missing / unreadable file, broken gzip, bad line
        message = str(exc) if args.log in str(exc) else f"{args.log}: {exc}"
        print(f"input error: {message}", file=sys.stderr)
        return 2
    report(detector.finish())
    summary = ", ".join(f"{t.name} {n}" for t, n in counts.items())
    range_note = "from the log" if args.max_range is None else f"{args.max_range:g} m"
    print(f"{len(times)} scans, {sum(counts.values())} nodes ({summary}); max range {range_note}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
