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

The values (SegmentConfig, Visit, Travel, Segmentation) are in perception.segconfig,
the stays of steps 1-2 (and the gather rule of step 3) in perception.stays, the door
rule's reading (SegmentConfig.crossed, door_places) in perception.doorfront.
"""
from __future__ import annotations

import math

import numpy as np

from perception.angles import angle_diff
from perception.crossed import CrossedConfig, RouteCrossings, with_crossed_doors
from perception.detector import star_from_scans
from perception.doorfront import door_front, door_refiner, route_of
from perception.doorsites import with_door_sites
from perception.passes import detect_places, make_run, visit_star
from perception.segconfig import Segmentation, SegmentConfig, StarRead, Travel, Visit
from perception.star import Star
from perception.startidy import dstate_near, tidy_star, with_travel_dstate
from perception.stays import (
    joined_visit,
    merge_turn_backs,
    motion_heading,
    one_place,
    pass_ends,
    path_length,
    raw_visits,
    split_excursions,
    stay_indices,
)


def _read_visits(records, xy: np.ndarray, spans, config: SegmentConfig, notes: list[str],
                 rooms: frozenset[int] = frozenset(), fronts: list | None = None):
    """(first, last, centre, star) of each span whose star, read from every scan of the
    stay and of the approach and departure within gather_m, is a place; consecutive
    ones at one place (centres within same_place_m) are one visit. A span whose first
    record is in ``rooms`` (a room of split_excursions) whose star reads no place is a
    dead end along the robot's arrival (it drove in and turned back). ``fronts``: where
    given, the centres that door_front gave (places only the crossed doors make) are
    appended to it (SegmentConfig.door_sites)."""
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
        front = None if first in rooms else door_front(plain, route, config)
        if front is not None and fronts is not None:
            fronts.append(front)
        centre = front or star.center
        if visits and one_place(config, xy, visits[-1][1], visits[-1][2], first, centre):
            visits[-1] = joined_visit(visits[-1], (first, last, centre, star), config)
            continue
        visits.append((first, last, centre, star))
    return visits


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


def _join_same_place(visits, xy: np.ndarray, config: SegmentConfig):
    """Consecutive visits at one place (a visit between them was dropped) are one visit."""
    out: list[tuple[int, int, tuple[float, float], Star]] = []
    for v in visits:
        if out and one_place(config, xy, out[-1][1], out[-1][2], v[0], v[2]):
            out[-1] = joined_visit(out[-1], v, config)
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
    fronts: list = []
    visits = _read_visits(records, xy, spans, config, notes, rooms, fronts)
    if config.door_sites:
        visits = _join_same_place(with_door_sites(records, xy, visits, fronts, route_of(records, config),
                                                  config, notes), xy, config)
    visits = _repair_ties(visits, xy, config, notes)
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
    travels = tuple(Travel(k, a.leave_dstate, k + 1, b.arrive_dstate, path_length(xy, a.last, b.first))
                    for k, (a, b) in enumerate(zip(out_visits, out_visits[1:])))
    return Segmentation(tuple(out_visits), travels, tuple(notes))
