"""Segment a recorded run into visits of place neighbourhoods and travels between them.

1. A PlaceDetector runs over the log; consecutive scans in a place
   neighbourhood form a raw visit.
2. A raw visit whose place is the one the previous visit was at (cores within
   ``same_place_m``) is the same visit: the robot turned back in the corridor
   without reaching another place, which is no travel.
3. Each visit's LPM is built from every scan of the stretch of trajectory
   around the visit that stays within ``gather_m`` of its core (a recorded log has a
   180-degree front laser and a scan every half metre: the scans of the
   approach see what lies behind the robot in the place).  Its star is read
   off that LPM, numbered from the arrival heading; a visit whose star turns
   out to be a plain corridor is dropped.
4. The dstate left along and the one arrived on are the travelable ones
   nearest the direction of motion on leaving / arriving; the travel length
   is the path length between the two neighbourhoods.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.detector import DetectorConfig, PlaceDetector, star_from_scans
from perception.star import TRAVELABLE, Star


class SegmentConfig(NamedTuple):
    detector: DetectorConfig = DetectorConfig()
    same_place_m: float = 1.5
    gather_m: float = 4.0
    motion_window_m: float = 0.8


class Visit(NamedTuple):
    """A stay in one place neighbourhood: records first..last (indices into the run)."""

    first: int
    last: int
    core_xy: tuple[float, float]
    star: Star
    arrive_dstate: int | None  # the dstate arrived on (None for the run's first visit)
    leave_dstate: int | None  # the dstate left along (None for the last visit)


class Travel(NamedTuple):
    from_visit: int
    leave_dstate: int
    to_visit: int
    arrive_dstate: int
    length_m: float


class Segmentation(NamedTuple):
    visits: tuple[Visit, ...]
    travels: tuple[Travel, ...]


def _path_length(xy: np.ndarray, i: int, j: int) -> float:
    if j <= i:
        return 0.0
    return float(np.hypot(*np.diff(xy[i:j + 1], axis=0).T).sum())


def _motion_heading(xy: np.ndarray, i: int, forward: bool, window_m: float) -> float | None:
    """Direction of motion around record i: looking back (arrival) or ahead (departure)."""
    j = i
    step = 1 if forward else -1
    while 0 <= j + step < len(xy) and math.dist(xy[j + step], xy[i]) < window_m:
        j += step
    if 0 <= j + step < len(xy):
        j += step
    d = (xy[j] - xy[i]) if forward else (xy[i] - xy[j])
    if math.hypot(*d) < 1e-6:
        return None
    return math.atan2(float(d[1]), float(d[0]))


def nearest_dstate(star: Star, heading: float | None, arriving: bool) -> int | None:
    """Travelable dstate nearest a heading; on arrival, one whose reverse is travelable
    (the robot came in through that reverse) may be non-travelable itself."""
    if heading is None:
        return None
    best = None
    for i, d in enumerate(star.dstates):
        ok = star.dstates[d.reverse_index].law in TRAVELABLE if arriving else d.law in TRAVELABLE
        if not ok:
            continue
        diff = abs(math.remainder(d.heading_rad - heading, 2 * math.pi))
        if best is None or diff < best[0]:
            best = (diff, i)
    return None if best is None else best[1]


def raw_visits(records, config: DetectorConfig = DetectorConfig()) -> list[tuple[int, int, tuple[float, float]]]:
    """(first, last, core) of each run of records the detector finds in a place neighbourhood."""
    det = PlaceDetector(config)
    out = []
    start = None
    cores = []
    for k, rec in enumerate(records):
        st = det.update(rec.scan, rec.pose)
        if st.in_place:
            if start is None:
                start = k
                cores = []
            cores.append(st.core_xy)
        elif start is not None:
            out.append((start, k - 1, tuple(np.median(np.array(cores), axis=0))))
            start = None
    if start is not None:
        out.append((start, len(records) - 1, tuple(np.median(np.array(cores), axis=0))))
    return out


def merge_turn_backs(raw, same_place_m: float):
    """Join consecutive raw visits at the same place (a turn-back in a corridor is no travel).
    The merged visit keeps the core of its longest raw visit (the steadiest reading)."""
    merged: list[list] = []  # [first, last, core, records of the core's raw visit]
    for first, last, core in raw:
        n = last - first + 1
        if merged and math.dist(merged[-1][2], core) < same_place_m:
            m = merged[-1]
            m[1] = last
            if n > m[3]:
                m[2], m[3] = core, n
        else:
            merged.append([first, last, core, n])
    return [(f, l, c) for f, l, c, _ in merged]


def segment_run(records, config: SegmentConfig = SegmentConfig()) -> Segmentation:
    """Visits and travels of a recorded run (records: perception.carmen.LaserRecord list)."""
    xy = np.array([r.pose[:2] for r in records], dtype=float)
    spans = merge_turn_backs(raw_visits(records, config.detector), config.same_place_m)
    visits: list[tuple[int, int, tuple[float, float], Star]] = []
    for k, (first, last, core) in enumerate(spans):
        # the scans of this stay, and of the approach and departure while within gather_m
        lo, hi = first, last
        while lo > 0 and math.dist(xy[lo - 1], core) <= config.gather_m:
            lo -= 1
        while hi + 1 < len(records) and math.dist(xy[hi + 1], core) <= config.gather_m:
            hi += 1
        near = [i for i in range(lo, hi + 1) if math.dist(xy[i], core) <= config.gather_m]
        arrival = _motion_heading(xy, first, False, config.motion_window_m) if k > 0 else None
        star = star_from_scans([(records[i].scan, records[i].pose) for i in near], core, arrival,
                               config.detector)
        if star is None or not star.is_place():
            continue
        if visits and math.dist(visits[-1][2], star.center) < config.same_place_m:
            f0, _, c0, s0 = visits[-1]
            visits[-1] = (f0, last, c0, s0)
            continue
        visits.append((first, last, star.center, star))
    out_visits = []
    travels = []
    for k, (first, last, core, star) in enumerate(visits):
        arrive = nearest_dstate(star, _motion_heading(xy, first, False, config.motion_window_m), True) if k else None
        leave = (nearest_dstate(star, _motion_heading(xy, last, True, config.motion_window_m), False)
                 if k + 1 < len(visits) else None)
        out_visits.append(Visit(first, last, core, star, arrive, leave))
    for k in range(len(out_visits) - 1):
        a, b = out_visits[k], out_visits[k + 1]
        if a.leave_dstate is None or b.arrive_dstate is None:
            continue
        travels.append(Travel(k, a.leave_dstate, k + 1, b.arrive_dstate, _path_length(xy, a.last, b.first)))
    return Segmentation(tuple(out_visits), tuple(travels))
