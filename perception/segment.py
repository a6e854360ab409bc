"""Segment a recorded run into visits of place neighbourhoods and travels between them.

1. Places are found pass by pass (perception.passes: a keyframe every half
   metre, the grid of its pass, one detection per place neighbourhood); with
   ``passes=None`` a PlaceDetector (a robot-following LPM) runs over the log
   instead and consecutive scans in a place neighbourhood form a raw visit.
2. A raw visit whose place is the one the previous visit was at (cores within
   ``same_place_m``) is the same visit: the robot turned back in the corridor
   without reaching another place, which is no travel; with ``excursion_m`` (off by
   default) a stay from which the route drives that far into a room and comes back is
   three visits (the place, the room, the place: split_excursions).
3. Each visit's LPM is built from every scan of the stretch of trajectory
   around the visit that stays within ``passes.window_m`` (``gather_m`` with
   the LPM detector) of its core (a recorded log has a
   180-degree front laser and a scan every half metre: the scans of the
   approach see what lies behind the robot in the place).  Its star is read
   off that LPM, numbered from the arrival heading; a visit whose star turns
   out to be a plain corridor is dropped.
   Its star is made a valid observation (perception.startidy: an outward
   ``none`` is midline, two fragments in one direction are one).
4. The dstate left along and the one arrived on are the usable ones nearest
   the direction of motion on leaving / arriving, within tie_tolerance_deg;
   a visit with none there is a misread place and is dropped (said in the
   notes), so that every travel is tied to a dstate at both ends and the log
   stays one trace. The travel length is the path length between the two
   neighbourhoods.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.angles import angle_diff
from perception.crossed import CrossedConfig, RouteCrossings, crossed_doors, with_crossed_doors
from perception.detector import DetectorConfig, PlaceDetector, star_from_scans
from perception.lpm import LpmConfig
from perception.passes import PassConfig, detect_places, make_run, visit_star
from perception.star import Star
from perception.startidy import dstate_near, tidy_star, with_travel_dstate


class StarRead(NamedTuple):
    """How each visit's star is read, apart from finding the visit (issue 11: the same
    star on every pass through a place; benchmarks/star_disagreement.py measured why
    one place's stars differ).
    crossed_doors: the doors the log's route crosses open a fragment in the visit's star
        (perception.crossed, CrossedConfig's defaults) once it is a place, but neither in
        the detector's place test nor in whether the star is a place: the visits stay those
        of the gateway rule alone (with SegmentConfig.crossed set, that rule applies instead).
    door_reach_m: with crossed_doors, a door gateway this far from the star's centre at most
        (CrossedConfig.reach_m).
    route_passes_m: every pass of the log's route within this of the star's centre (a run
        of poses that close) repairs the star as the visit's own arrival and departure do
        (perception.startidy.with_travel_dstate: a fragment the robot drove along on some
        pass is there on every pass; an ending fragment it drove on through goes through);
        0: only the visit's own motion (the old rule). A new fragment goes through a gateway
        of the star that opens none (a door, within route_gateway_deg of the motion), along
        the gateway; with route_free_heading also, where no gateway is, along the motion
        (every pass along its own motion was measured worse: one door read at headings 40
        degrees apart on Freiburg's passes; docs/results/real-logs.md, "Issue 11,
        session 10: the same star")."""

    crossed_doors: bool = False
    door_reach_m: float = CrossedConfig().reach_m
    route_passes_m: float = 0.0
    route_gateway_deg: float = 45.0
    route_free_heading: bool = False


class SegmentConfig(NamedTuple):
    """detector: reads each visit's star (5 cm LPM); detect: finds the place neighbourhoods
    along the run (a 10 cm LPM analysed every half metre: the scan-by-scan search is what
    costs, and a place neighbourhood is metres wide).
    same_place_m: consecutive visits whose centres are this close are one visit (2.5 m
        with the pass-by-pass detector, PASS_DETECTOR).
    gather_m: the scans within this of a visit's centre, around its stay, make its LPM.
    motion_window_m: the stretch of trajectory that gives the direction of leaving / arriving.
    tie_tolerance_deg: a travel leaves along (arrives on) a dstate at most this far from
        the direction of motion, or the visit is dropped as a misread place.
    min_separation_deg: two fragments of a star pointing closer than this: one is dropped.
    crossed: a door (a gateway that opens no fragment) opens one, ending at the place, on
        every pass when the log's route crosses it somewhere (perception.crossed), both in
        the place test and in the visit's star; None: the gateway rule alone.
    door_join_m, door_join_path_m: with ``crossed``, consecutive visits whose centres are
        closer than door_join_m, the route between them at most door_join_path_m, are one
        visit too: a door's junction and the junction or turn beside it, or two doors on
        either side of a corridor, are one place (docs/log-truth.md: doors within about
        1.5 m of each other share one junction; perception's cores of two such doors sit
        1.7-2.0 m apart on the develop logs, issue 11, session 14). The route bound keeps a
        loop that comes back near its start two visits. With the door rule a joined visit
        keeps the centre and star of its longer stay.
    door_places: the door rule in reading only: the places the detector finds (with the
        gateway rule alone, so the same stays as without it) are read with the doors the
        log's route crosses (perception.crossed, CrossedConfig's defaults): a stay in front
        of a door the robot goes through, somewhere in the log, is a place (docs/log-truth.md:
        the corridor point in front of the door of a room the robot drives into is a
        junction) and stands in front of that door (door_front). ``crossed`` (the door rule
        in the detector too) implies it. Off by default (issue 11, session 15).
    approach: every visit stands where its pass came closest to its place (Visit.approach;
        the door rule implies it). Off by default.
    excursion_m: a stay from which the route goes at least this far (m) and comes back to
        within EXCURSION_BACK of it (a room the robot drives into from the place and turns
        back in) is three visits: the place, the room at the route's farthest point, the
        place again (split_excursions; docs/log-truth.md: a room the robot turns back in is a
        place); a room whose star reads no place is the dead end the robot drove into and
        out of. 0: off (the default).
        With approach and excursion_m 2.0 (issue 11, session 15) both develop logs' same-place
        and segment precision and recall went up, raw Intel's too, CSAIL's (held out) down: so
        both stay off (docs/results/real-logs.md, "Issue 11, session 15")."""

    detector: DetectorConfig = DetectorConfig()
    detect: DetectorConfig = DetectorConfig(lpm=LpmConfig(resolution_m=0.1), analyse_every_m=0.5)
    same_place_m: float = 1.5
    gather_m: float = 4.0
    motion_window_m: float = 0.8
    tie_tolerance_deg: float = 60.0
    min_separation_deg: float = 15.0
    passes: PassConfig | None = None
    crossed: CrossedConfig | None = None
    star_read: StarRead = StarRead()
    door_join_m: float = 2.0
    door_join_path_m: float = 3.0
    door_places: bool = False
    approach: bool = False
    excursion_m: float = 0.0


# The pass-by-pass place detector (perception.passes) as a whole configuration: it
# finds more passes and makes one place's stars agree more often, but on the shared
# logs the abducer's maps from it are not better and the replay is 2-3 times slower
# (README "Real laser logs"), so the LPM detector above stays the default.
PASS_DETECTOR = SegmentConfig(same_place_m=2.5, passes=PassConfig())
DETECTORS = {"lpm": SegmentConfig(), "passes": PASS_DETECTOR}


class Visit(NamedTuple):
    """A stay in one place neighbourhood: records first..last (indices into the run)."""

    first: int
    last: int
    core_xy: tuple[float, float]
    star: Star
    arrive_dstate: int | None  # the dstate arrived on (None for the run's first visit)
    leave_dstate: int | None  # the dstate left along (None for the last visit)

    approach: bool = False  # nearest_record looks along the approach and departure too (SegmentConfig.approach)

    def nearest_record(self, records) -> int:
        """The record of this visit where the robot stood nearest its place centre (the
        visit's pose: its position, its truth place). With ``approach`` (SegmentConfig.approach,
        or the door rule) also of the approach before the visit's records and
        the departure after them while the route still comes closer to the centre: a
        visit the detector saw from a few metres off, a single record, stands where the
        pass came closest to the place, not where it first saw it (issue 11, session 14)."""
        cx, cy = self.core_xy

        def d2(i: int) -> float:
            return (records[i].pose.x - cx) ** 2 + (records[i].pose.y - cy) ** 2
        best = min(range(self.first, self.last + 1), key=d2)
        if not self.approach:
            return best
        lo, hi = self.first, self.last
        while lo > 0 and d2(lo - 1) < d2(lo):
            lo -= 1
        while hi + 1 < len(records) and d2(hi + 1) < d2(hi):
            hi += 1
        return min((lo, best, hi), key=lambda i: (d2(i), i))


class Travel(NamedTuple):
    from_visit: int
    leave_dstate: int
    to_visit: int
    arrive_dstate: int
    length_m: float


class Segmentation(NamedTuple):
    visits: tuple[Visit, ...]
    travels: tuple[Travel, ...]
    notes: tuple[str, ...] = ()  # what perception repaired or dropped, one line each


def _path_length(xy: np.ndarray, i: int, j: int) -> float:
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
            and _path_length(xy, a_last, b_first) <= config.door_join_path_m)


def _joined(a, b, config: SegmentConfig):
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


def _read_visits(records, xy: np.ndarray, spans, config: SegmentConfig, notes: list[str],
                 rooms: frozenset[int] = frozenset()):
    """(first, last, centre, star) of each span whose star, read from every scan of the
    stay and of the approach and departure within gather_m, is a place; consecutive
    ones at one place (centres within same_place_m) are one visit. A span whose first
    record is in ``rooms`` (a room of split_excursions) whose star reads no place is a
    dead end along the robot's arrival (it drove in and turned back)."""
    tol = math.radians(config.min_separation_deg)
    run = make_run(records, config.passes) if config.passes is not None else None
    route = route_of(records, config)
    star_route = (RouteCrossings([r.pose[:2] for r in records])
                  if route is None and config.star_read.crossed_doors else None)
    visits: list[tuple[int, int, tuple[float, float], Star]] = []
    for k, (first, last, core) in enumerate(spans):
        near = stay_indices(xy, first, last, core, config.gather_m)
        arrival = motion_heading(xy, first, False, config.motion_window_m) if k > 0 else None
        if config.passes is None:
            star = star_from_scans([(records[i].scan, records[i].pose) for i in near], core, arrival,
                                   config.detector)
        else:
            star = visit_star(run, first, last, core, arrival, config.passes, config.detector.lpm)
        plain = star
        if star is not None:
            star = with_crossed_doors(star, route, config.crossed or CrossedConfig())
        if star is not None and first in rooms and not star.is_place() and arrival is not None:
            star = with_travel_dstate(star, arrival, math.radians(config.tie_tolerance_deg), True)[0]
        if star is None or not star.is_place():
            continue
        star, fixes = _tidy_with_doors(star, star_route, tol, config.star_read)
        if not star.is_place():
            continue
        star = _with_route_passes(star, xy, config)
        notes.extend(f"scans {first}-{last}: {fix}" for fix in fixes)
        centre = (None if first in rooms else door_front(plain, route, config)) or star.center
        if visits and one_place(config, xy, visits[-1][1], visits[-1][2], first, centre):
            visits[-1] = _joined(visits[-1], (first, last, centre, star), config)
            continue
        visits.append((first, last, centre, star))
    return visits


#: door_front: a fragment of the star this close to square with a door is the corridor the
#: door opens off (a door's outward heading is read up to 25 degrees off square; degrees).
FRONT_AXIS_DEG = 45.0


def door_front(plain: Star, route: RouteCrossings | None, config: SegmentConfig) -> tuple[float, float] | None:
    """Where a place that only the door rule makes (``plain``, its star without the doors
    the route crosses, is no place) stands: in the corridor in front of the crossed door
    nearest its core (docs/log-truth.md), the door's foot on the corridor's axis (the line
    through the core along the fragment that runs across the door, within FRONT_AXIS_DEG of
    square to the door's outward heading; else square to it). The medial axis's core that the
    door is credited to can sit up to CrossedConfig.reach_m along the corridor from the
    door (issue 11, session 14: 1.4-2.2 m on the develop logs). None: not such a place."""
    if route is None or plain.is_place():
        return None
    doors = crossed_doors(plain, route, config.crossed or CrossedConfig())
    if not doors:
        return None
    door = min(doors, key=lambda g: (math.dist(g.point, plain.center), g.point))
    axis = door.outward_rad + math.pi / 2
    along = [d.heading_rad for d in plain.dstates if d.outward
             and angle_diff(2 * d.heading_rad, 2 * axis) <= math.radians(2 * FRONT_AXIS_DEG)]
    if along:   # the corridor's own heading, when a fragment runs across the door's
        axis = min(along, key=lambda h: (angle_diff(2 * h, 2 * axis), h))
    ux, uy = math.cos(axis), math.sin(axis)
    cx, cy = plain.center
    t = (door.point[0] - cx) * ux + (door.point[1] - cy) * uy
    return (cx + t * ux, cy + t * uy)


def pass_ends(xy: np.ndarray, centre, radius_m: float) -> list[tuple[int, int]]:
    """(first, last) record of each run of the route's poses within ``radius_m`` of ``centre``."""
    near = np.hypot(xy[:, 0] - centre[0], xy[:, 1] - centre[1]) <= radius_m
    edges = np.flatnonzero(np.diff(np.concatenate([[0], near.astype(np.int8), [0]])))
    return [(int(a), int(b) - 1) for a, b in zip(edges[::2], edges[1::2])]


def _with_route_passes(star: Star, xy: np.ndarray, config: SegmentConfig) -> Star:
    """StarRead.route_passes_m: the star repaired by the arrival and departure of every pass
    of the route near its centre, kept only while it stays a place (see _route_repair)."""
    radius = config.star_read.route_passes_m
    if radius <= 0:
        return star
    for first, last in pass_ends(xy, star.center, radius):
        for heading, arriving in ((motion_heading(xy, first, False, config.motion_window_m), True),
                                  (motion_heading(xy, last, True, config.motion_window_m), False)):
            if heading is None or (arriving and first == 0) or (not arriving and last == len(xy) - 1):
                continue
            repaired = _route_repair(star, heading, arriving, config)
            if repaired.is_place():
                star = repaired
    return star


def _route_repair(star: Star, heading: float, arriving: bool, config: SegmentConfig) -> Star:
    """One pass's motion read into the star: nothing when a usable dstate is within
    tie_tolerance_deg; an ending fragment it drove on through goes through; else a fragment
    through the gateway that opens none (a door) within route_gateway_deg of the motion,
    along that gateway (the opening's heading, not the pass's: every pass adds the same
    one); with route_free_heading, else one along the motion itself (as _repair_ties)."""
    tol = math.radians(config.tie_tolerance_deg)
    read = config.star_read
    if dstate_near(star.dstates, heading, tol, arriving) is not None:
        return star
    out = heading + math.pi if arriving else heading
    if any(not d.outward and angle_diff(d.heading_rad, out) < tol for d in star.dstates):
        return with_travel_dstate(star, heading, tol, arriving)[0]
    doors = [g for g in star.gateways if not g.opens_fragment
             and angle_diff(g.outward_rad, out) <= math.radians(read.route_gateway_deg)]
    if doors:
        g = min(doors, key=lambda g: (angle_diff(g.outward_rad, out), g.point))
        return with_travel_dstate(star, g.outward_rad, tol, False, g)[0]
    return with_travel_dstate(star, heading, tol, arriving)[0] if read.route_free_heading else star


def _tidy_with_doors(star: Star, route: RouteCrossings | None, tol: float,
                     read: StarRead) -> tuple[Star, list[str]]:
    """The star tidied (perception.startidy) and its notes; with StarRead.crossed_doors's
    ``route``, with the doors the route crosses when the star is a place with and without
    them (a dead end whose door the route goes through would read as a plain corridor):
    the visits stay those of the gateway rule."""
    tidied, fixes = tidy_star(star, tol)
    if route is None or not tidied.is_place():
        return tidied, fixes
    doors, door_fixes = tidy_star(with_crossed_doors(star, route, CrossedConfig(reach_m=read.door_reach_m)), tol)
    return (doors, door_fixes) if doors.is_place() else (tidied, fixes)


def _repair_ties(visits, xy: np.ndarray, config: SegmentConfig, notes: list[str]):
    """Each visit's star with a usable dstate where the robot arrived and left, when a
    repair can give one (perception.startidy.with_travel_dstate), said in the notes."""
    tol = math.radians(config.tie_tolerance_deg)
    out = []
    for k, (first, last, core, star) in enumerate(visits):
        ends = [(motion_heading(xy, first, False, config.motion_window_m), True)] if k > 0 else []
        if k + 1 < len(visits):
            ends.append((motion_heading(xy, last, True, config.motion_window_m), False))
        for heading, arriving in ends:
            if heading is None:
                continue
            star, note = with_travel_dstate(star, heading, tol, arriving)
            if note:
                notes.append(f"scans {first}-{last}: {note}")
        out.append((first, last, core, star))
    return out


def _untied_visit(visits, xy: np.ndarray, config: SegmentConfig) -> tuple[int, str] | None:
    """The first visit that a travel cannot be tied to: no usable dstate within
    tie_tolerance_deg of the direction the robot left (or arrived) in."""
    tol = math.radians(config.tie_tolerance_deg)
    for k, (first, last, _, star) in enumerate(visits):
        if k > 0 and dstate_near(star.dstates, motion_heading(xy, first, False, config.motion_window_m),
                                 tol, True) is None:
            return k, "no dstate to arrive on"
        if k + 1 < len(visits) and dstate_near(star.dstates, motion_heading(xy, last, True, config.motion_window_m),
                                               tol, False) is None:
            return k, "no dstate to leave along"
    return None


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


def _join_same_place(visits, xy: np.ndarray, config: SegmentConfig):
    """Consecutive visits at one place (a visit between them was dropped) are one visit."""
    out: list[tuple[int, int, tuple[float, float], Star]] = []
    for v in visits:
        if out and one_place(config, xy, out[-1][1], out[-1][2], v[0], v[2]):
            out[-1] = _joined(out[-1], v, config)
        else:
            out.append(v)
    return out


def segment_run(records, config: SegmentConfig = SegmentConfig()) -> Segmentation:
    """Visits and travels of a recorded run (records: perception.carmen.LaserRecord list).
    Every travel between consecutive visits is tied to a dstate at both ends: a visit
    whose star offers none in the direction of motion is dropped (a misread place) and
    said in ``notes``, as are the repairs of perception.startidy."""
    found = (raw_visits(records, config.detect, door_refiner(records, config)) if config.passes is None
             else detect_places(records, config.passes))
    return segment_found(records, found, config)


def route_of(records, config: SegmentConfig) -> RouteCrossings | None:
    """The log's route as perception.crossed asks it, when ``config.crossed`` or
    ``config.door_places`` is on."""
    if config.crossed is None and not config.door_places:
        return None
    return RouteCrossings([r.pose[:2] for r in records])


def reading_refiner(records, config: SegmentConfig):
    """How a visit's star is refined when read (a joint star too): the doors the route
    crosses, with the door rule (``crossed``) or ``door_places``; None when neither."""
    route = route_of(records, config)
    if route is None:
        return None
    return lambda star: with_crossed_doors(star, route, config.crossed or CrossedConfig())


def door_refiner(records, config: SegmentConfig):
    """The detector's star refinement: the doors the route crosses (None when off)."""
    if config.crossed is None:
        return None
    route = route_of(records, config)
    return lambda star: with_crossed_doors(star, route, config.crossed)


def segment_found(records, found, config: SegmentConfig = SegmentConfig()) -> Segmentation:
    """segment_run's steps 2-4 on the place detections ``found`` ((first, last, core)
    of each, as raw_visits gives them): what a diagnosis that traces the detector calls."""
    xy = np.array([r.pose[:2] for r in records], dtype=float)
    notes: list[str] = []
    spans = merge_turn_backs(found, config.same_place_m, lambda *ends: one_place(config, xy, *ends))
    rooms: frozenset[int] = frozenset()
    if config.excursion_m > 0:
        split = [split_excursions(span, xy, config.excursion_m) for span in spans]
        rooms = frozenset(part[0] for parts in split for part in parts[1::2])
        spans = [part for parts in split for part in parts]
    visits = _repair_ties(_read_visits(records, xy, spans, config, notes, rooms), xy, config, notes)
    while (bad := _untied_visit(visits, xy, config)) is not None:
        k, why = bad
        first, last, core, _ = visits[k]
        notes.append(f"scans {first}-{last}: place at ({core[0]:.1f}, {core[1]:.1f}) dropped ({why})")
        visits = _join_same_place(visits[:k] + visits[k + 1:], xy, config)
    return tied(xy, visits, config, notes)


def tied(xy: np.ndarray, visits, config: SegmentConfig, notes) -> Segmentation:
    """The Segmentation of ``visits`` ((first, last, core, star) in route order) with
    every travel between consecutive visits tied to the dstate nearest its direction of
    motion at both ends (None where the star holds none there)."""
    tol = math.radians(config.tie_tolerance_deg)
    out_visits = []
    for k, (first, last, core, star) in enumerate(visits):
        arrive = (dstate_near(star.dstates, motion_heading(xy, first, False, config.motion_window_m), tol, True)
                  if k else None)
        leave = (dstate_near(star.dstates, motion_heading(xy, last, True, config.motion_window_m), tol, False)
                 if k + 1 < len(visits) else None)
        out_visits.append(Visit(first, last, core, star, arrive, leave, config.crossed is not None or config.approach))
    travels = tuple(Travel(k, a.leave_dstate, k + 1, b.arrive_dstate, _path_length(xy, a.last, b.first))
                    for k, (a, b) in enumerate(zip(out_visits, out_visits[1:])))
    return Segmentation(tuple(out_visits), travels, tuple(notes))
