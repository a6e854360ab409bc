"""Free-beam nodes: node detection along a run, from the openings of each range scan.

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

One scan's openings, node type and node location are :mod:`perception.openings`;
this module detects node regions along a run and has the command line.

Frames and units: a scan is numpy arrays of ranges (metres) and beam angles
(radians, counter-clockwise, robot frame, strictly increasing); a reading
``>= max_range`` or not finite (inf, nan) is a free beam. Opening directions
are radians in [-pi, pi), robot frame; detected nodes are in the frame of the
poses fed to the detector. Everything is deterministic.
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import Iterable, NamedTuple, Sequence

import numpy as np

from perception.angles import angle_diff, wrap_angle
from perception.carmen import LaserRecord, read_carmen
from perception.openings import FreeBeamConfig, NodeType, ScanOpenings, find_openings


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
    k = int(np.argmin([angle_diff(back, float(a)) for a in np.asarray(angles, dtype=float)]))
    step = float(np.median(np.diff(angles)))
    r = float(np.asarray(ranges, dtype=float)[k])
    if angle_diff(back, float(angles[k])) > step or not math.isfinite(r) or r >= max_range:
        return math.inf
    return r


def _pair_angle(openings: ScanOpenings) -> float | None:
    """theta_t: the angle between the two openings, radians (None unless exactly two)."""
    if len(openings.openings) != 2:
        return None
    a, b = openings.openings
    return angle_diff(a.direction, b.direction)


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
        reading = _Reading(self._count, _back_range(ranges, angles, max_range, openings),
                           min(len(openings.openings), 3), _pair_angle(openings),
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
def _positive(kind):
    """An argparse type: ``kind`` of the text, which must be positive."""
    def parse(text: str):
        value = kind(text)
        if not value > 0:
            raise argparse.ArgumentTypeError(f"must be positive, got {text}")
        return value
    return parse


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="python -m perception.freebeam",
                                 description="Free-beam nodes (types I/II/III, paper 001) along a CARMEN log.")
    ap.add_argument("log", help="CARMEN log file (.log, .clf, optionally .gz)")
    ap.add_argument("--max-range", type=_positive(float), default=None, metavar="M",
                    help="free-beam maximum range, metres: a reading >= M is a free beam "
                         "(default: the sensor's maximum range given by the log; never more than it)")
    ap.add_argument("--limit", type=_positive(int), default=None, metavar="N", help="stop after N scans")
    return ap


class _NodePrinter:
    """Prints each node as its region closes and counts them by type; ``times`` holds the
    timestamp of every scan fed so far."""

    def __init__(self) -> None:
        self.times: list[float] = []
        self.counts = {t: 0 for t in (NodeType.I, NodeType.II, NodeType.III)}

    @property
    def total(self) -> int:
        return sum(self.counts.values())

    def report(self, nodes: list[FreeBeamNode]) -> None:
        for node in nodes:
            k = self.total
            self.counts[node.node_type] += 1
            dirs = " ".join(f"{math.degrees(d):+.0f}" for d in node.directions)
            print(f"node {k:4d}  scan {node.scan_index:5d}  t {self.times[node.scan_index]:.2f}  "
                  f"type {node.node_type.name:3s}  at ({node.position[0]:+8.2f}, {node.position[1]:+8.2f}) m  "
                  f"openings {dirs} deg")


def _feed_log(log: str, max_range_m: float | None, limit: int | None,
              detector: FreeBeamNodeDetector, printer: _NodePrinter) -> None:
    """Every laser scan of the log (up to ``limit``) into the detector at its odometry pose,
    with progress on stderr; a ValueError (naming the file) for a bad scan or no scan."""
    for record in read_carmen(log):
        if not isinstance(record, LaserRecord):
            continue
        if limit is not None and len(printer.times) >= limit:
            break
        scan = record.scan
        max_range = scan.max_range if max_range_m is None else min(max_range_m, scan.max_range)
        printer.times.append(record.timestamp)
        try:
            printer.report(detector.update(scan.ranges, scan.angles, max_range, record.odom))
        except ValueError as exc:
            raise ValueError(f"{log}: laser scan {len(printer.times) - 1}: {exc}") from None
        if len(printer.times) % 1000 == 0:
            print(f"... {len(printer.times)} scans, {printer.total} nodes", file=sys.stderr, flush=True)
    if not printer.times:
        raise ValueError(f"{log}: no laser scans (no FLASER or ROBOTLASER1 lines)")


def main(argv: Sequence[str] | None = None) -> int:
    """``python -m perception.freebeam LOG [--max-range M] [--limit N]``: free-beam nodes of a
    recorded CARMEN log (FLASER / ROBOTLASER1 lines, plain or ``.gz``).

    Runs :class:`FreeBeamNodeDetector` (default :class:`DetectorConfig`: the paper's rules)
    over the log's scans at their odometry poses, to see what the cooperative-exploration
    seed's place detector makes of real data without the simulator. Prints one line per
    node as its region closes (odometry frame; opening directions in degrees, CCW), then
    a count per type. Returns 0, or 2 on bad input (``input error:`` on stderr).
    """
    args = _parser().parse_args(argv)
    detector = FreeBeamNodeDetector()
    printer = _NodePrinter()
    try:
        _feed_log(args.log, args.max_range, args.limit, detector, printer)
    except (OSError, EOFError, ValueError) as exc:  # missing / unreadable file, broken gzip, bad line
        message = str(exc) if args.log in str(exc) else f"{args.log}: {exc}"
        print(f"input error: {message}", file=sys.stderr)
        return 2
    printer.report(detector.finish())
    summary = ", ".join(f"{t.name} {n}" for t, n in printer.counts.items())
    range_note = "from the log" if args.max_range is None else f"{args.max_range:g} m"
    print(f"{len(printer.times)} scans, {printer.total} nodes ({summary}); max range {range_note}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
