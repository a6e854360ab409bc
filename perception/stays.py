"""Where a recorded run stays in a place neighbourhood (perception.segment, steps 1-2):
the runs of records the place detector finds in one, consecutive ones at one place
joined (a turn-back in a corridor is no travel), a stay split where the route drives
into a room and comes back (SegmentConfig.excursion_m), the records around a stay that
make its LPM (the gather rule), and the direction of motion and path length along the
run. Positions in metres in the log's frame; headings in radians."""

from __future__ import annotations

import math

import numpy as np

from perception.detector import DetectorConfig, PlaceDetector
from perception.segconfig import SegmentConfig


def path_length(xy: np.ndarray, i: int, j: int) -> float:
    """The length (m) of the run's trajectory ``xy`` from record i to record j (0 when j <= i)."""
    if j <= i:
        return 0.0
    return float(np.hypot(*np.diff(xy[i:j + 1], axis=0).T).sum())


def motion_heading(xy: np.ndarray, i: int, forward: bool, window_m: float) -> float | None:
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


def end_headings(xy: np.ndarray, first: int, last: int, arrives: bool, leaves: bool,
                 window_m: float) -> list[tuple[float, bool]]:
    """(heading, arriving) of a visit's arrival at record ``first`` (when ``arrives``: not the
    run's first visit) and its departure from record ``last`` (when ``leaves``: not the last);
    an end whose motion_heading is unknown is left out."""
    out = []
    if arrives:
        out.append((motion_heading(xy, first, False, window_m), True))
    if leaves:
        out.append((motion_heading(xy, last, True, window_m), False))
    return [(h, a) for h, a in out if h is not None]


def raw_visits(records, config: DetectorConfig = DetectorConfig(),
               refine=None) -> list[tuple[int, int, tuple[float, float]]]:
    """(first, last, core) of each run of records the detector finds in a place neighbourhood
    (``refine``: PlaceDetector's, applied to each star before the place test)."""
    return runs_in_place(records, PlaceDetector(config, refine))


def runs_in_place(records, det: PlaceDetector) -> list[tuple[int, int, tuple[float, float]]]:
    """(first, last, core) of each run of records that ``det`` (a PlaceDetector, or one
    that traces it) finds in a place neighbourhood, the core the median of the run's."""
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


def one_place(config: SegmentConfig, xy: np.ndarray, a_last: int, a_xy, b_first: int, b_xy) -> bool:
    """Whether consecutive visits (the first ending at record ``a_last``, centred at ``a_xy``;
    the next starting at ``b_first``, at ``b_xy``) are one: centres within same_place_m,
    or, with the door rule, within door_join_m with a short route between (SegmentConfig)."""
    d = math.dist(a_xy, b_xy)
    if d < config.same_place_m:
        return True
    return (config.crossed is not None and d < config.door_join_m
            and path_length(xy, a_last, b_first) <= config.door_join_path_m)


def joined_visit(a, b, config: SegmentConfig):
    """Visit ``a`` (first, last, centre, star) and the next one ``b`` as one visit: ``a``'s
    centre and star (with the door rule, those of the longer stay of the two)."""
    keep = b if config.crossed is not None and b[1] - b[0] > a[1] - a[0] else a
    return (a[0], b[1], keep[2], keep[3])


def merge_turn_backs(raw, same_place_m: float, joined=None):
    """Join consecutive raw visits at the same place (a turn-back in a corridor is no travel;
    ``joined(last, core, first, core)``: one_place's test instead of same_place_m).
    The merged visit keeps the core of its longest raw visit (the steadiest reading)."""
    merged: list[list] = []  # [first, last, core, records of the core's raw visit]
    for first, last, core in raw:
        n = last - first + 1
        if merged and (joined(merged[-1][1], merged[-1][2], first, core) if joined is not None
                       else math.dist(merged[-1][2], core) < same_place_m):
            m = merged[-1]
            m[1] = last
            if n > m[3]:
                m[2], m[3] = core, n
        else:
            merged.append([first, last, core, n])
    return [(f, l, c) for f, l, c, _ in merged]


def stay_indices(xy, first: int, last: int, centre, gather_m: float) -> list[int]:
    """The gather rule: the records of the stretch of trajectory (``xy``, one
    (x, y) per record) around records first..last that stays within
    ``gather_m`` of ``centre``, and of them those within ``gather_m``: a
    visit's stay with its approach and departure."""
    lo, hi = first, last
    while lo > 0 and math.dist(xy[lo - 1], centre) <= gather_m:
        lo -= 1
    while hi + 1 < len(xy) and math.dist(xy[hi + 1], centre) <= gather_m:
        hi += 1
    return [i for i in range(lo, hi + 1) if math.dist(xy[i], centre) <= gather_m]


def pass_ends(xy: np.ndarray, centre, radius_m: float) -> list[tuple[int, int]]:
    """(first, last) record of each run of the route's poses within ``radius_m`` of ``centre``."""
    near = np.hypot(xy[:, 0] - centre[0], xy[:, 1] - centre[1]) <= radius_m
    edges = np.flatnonzero(np.diff(np.concatenate([[0], near.astype(np.int8), [0]])))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]


#: split_excursions: the route is back at the place within this share of excursion_m of
#: its core (a stay's first records can stand 1.5 m from the core it is read at).
EXCURSION_BACK = 0.75


def split_excursions(span, xy: np.ndarray, excursion_m: float) -> list:
    """A stay (first, last, core) as the stays it holds: when the route within it goes at
    least ``excursion_m`` from the core, having stood within EXCURSION_BACK of that before,
    and comes back within it after (the robot drove off the place, into a room, and came
    back), three stays: the place up to the record it last stood that close before, the
    room (the records between, its core the route's farthest point) and the place again
    from the record it is back; the two place stays are split again the same way. Else
    the stay as it is."""
    first, last, core = span
    d = np.hypot(xy[first:last + 1, 0] - core[0], xy[first:last + 1, 1] - core[1])
    far = int(d.argmax())
    back = EXCURSION_BACK * excursion_m
    if d[far] < excursion_m or d[:far].min(initial=np.inf) > back or d[far:].min() > back:
        return [span]
    a = max(i for i in range(far + 1) if d[i] <= back)
    b = min(i for i in range(far, len(d)) if d[i] <= back)
    room = (first + a + 1, first + b - 1, (float(xy[first + far, 0]), float(xy[first + far, 1])))
    return (split_excursions((first, first + a, core), xy, excursion_m) + [room]
            + split_excursions((first + b, last, core), xy, excursion_m))
