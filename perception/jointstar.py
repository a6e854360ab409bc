"""One star for the visits whose scans coincide (issue 11, session 13; on in replay: bridge.replay.replay.JOINT_STARS).

A place's star in the map is the star of its first visit (asp/misperception.lp),
and on the develop logs the largest class of same-place pairs a replayed map
keeps apart is pairs that stood within P2's reach or whose scans coincide
(perception.coincide, P4), whose stars were read differently on the two
passes (benchmarks/diag_ungrouped.py; docs/results/real-logs.md, "Issue 11, session 13"): a
door or side arm seen on one pass and not on the other, so the later visit
needs realigned items, a passed travel or an A7 turn the map will not pay.

Perception already knows that such visits stood at one place in one frame:
their scans coincide as posed. So it can read *one* star for all of them:
every scan of every member's stay in one LPM around the first member's
centre, the star tidied as segment reads a visit's, then repaired by every
member's arrival and departure (perception.startidy.with_travel_dstate),
and given to every member. The members' stars are then equal as read
(same laws, reverse pairs and headings), so A1 and A7 hold between them.
A group whose joint star is no place, or leaves some member with no dstate
to arrive on or leave along, keeps its members' own stars.

Groups are cliques of the coincident pairs (every two members coincide), so
that a visit whose scans coincide with two neighbouring places' does not
chain them into one group. Imports nothing from bridge or sim.
"""
from __future__ import annotations

import math

import numpy as np

from perception.detector import star_from_scans
from perception.doorfront import reading_refiner
from perception.segconfig import Segmentation, SegmentConfig
from perception.segment import tied
from perception.star import Star
from perception.startidy import dstate_near, tidy_star, with_travel_dstate
from perception.stays import end_headings, motion_heading, stay_indices


def groups_of(pairs, n: int) -> list[list[int]]:
    """Groups of two visits or more (each sorted) over visits 0..n-1 in which every two
    visits coincide (``pairs`` (u, t)): within each connected component of the pairs,
    the largest such clique first (ties: the earliest visits), then the largest of the
    visits left, and so on. A chain (u with v, v with w, not u with w) is not one group:
    two neighbouring places' scans may each coincide with a visit between them."""
    edges = {(min(u, t), max(u, t)) for u, t in pairs}
    parent = list(range(n))

    def root(v: int) -> int:
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v
    for u, t in edges:
        parent[root(t)] = root(u)
    comps: dict[int, list[int]] = {}
    for v in range(n):
        comps.setdefault(root(v), []).append(v)
    out = []
    for comp in comps.values():
        left = list(comp)
        while len(left) > 1:
            best = _largest_clique(left, edges)
            if len(best) < 2:
                break
            out.append(best)
            left = [v for v in left if v not in best]
    return sorted(out)


def _largest_clique(vs: list[int], edges: set[tuple[int, int]]) -> list[int]:
    """The largest subset of ``vs`` (sorted) whose every two members are an edge; ties:
    the lexicographically first. Components are a handful of visits: plain search."""
    best: list[int] = vs[:1]

    def grow(chosen: list[int], rest: list[int]) -> None:
        nonlocal best
        if len(chosen) > len(best) or (len(chosen) == len(best) and chosen < best):
            best = list(chosen)
        for i, v in enumerate(rest):
            if all((min(c, v), max(c, v)) in edges for c in chosen):
                grow(chosen + [v], rest[i + 1:])
    grow([], sorted(vs))
    return best


def joint_star(records, seg: Segmentation, group: list[int], xy: np.ndarray,
               config: SegmentConfig, refine=None) -> Star | None:
    """The star read from every scan of the group's stays, tidied and repaired by every
    member's arrival and departure (with the door rule, SegmentConfig.crossed or door_places,
    ``refine``, perception.doorfront.reading_refiner, opens the doors the route crosses first, as in the
    members' own reading); None when it is no place or leaves a member untied."""
    first = seg.visits[group[0]]
    near = sorted({i for v in group for i in stay_indices(xy, seg.visits[v].first, seg.visits[v].last,
                                                              seg.visits[v].core_xy, config.gather_m)})
    arrival = motion_heading(xy, first.first, False, config.motion_window_m) if group[0] > 0 else None
    star = star_from_scans([(records[i].scan, records[i].pose) for i in near], first.core_xy, arrival,
                           config.detector)
    if star is not None and refine is not None:
        star = refine(star)
    if star is None or not star.is_place():
        return None
    star, _ = tidy_star(star, math.radians(config.min_separation_deg))
    if not star.is_place():
        return None
    tol = math.radians(config.tie_tolerance_deg)
    ends = [e for v in group for e in end_headings(xy, seg.visits[v].first, seg.visits[v].last, v > 0,
                                                   v + 1 < len(seg.visits), config.motion_window_m)]
    for heading, arriving in ends:
        star, _ = with_travel_dstate(star, heading, tol, arriving)
    if not star.is_place() or any(dstate_near(star.dstates, h, tol, a) is None for h, a in ends):
        return None
    return star


def one_core(a, b) -> bool:
    """Whether visits ``a`` and ``b`` (perception.segconfig.Visit) read one place core: each
    star's core (Star.center) lies within the other's maximal free disc (core_clearance_m,
    the place's size as read; unknown, 0: yes). Two neighbouring places' visits can stand
    within P4's reach and their scans coincide (Intel's T0 and T29, T33 and T34; a room's
    visit and the hall beside it), while their cores are metres apart."""
    ra, rb = a.star.core_clearance_m, b.star.core_clearance_m
    if ra <= 0 or rb <= 0:
        return True
    return math.dist(a.star.center, b.star.center) <= min(ra, rb)


def with_joint_stars(records, seg: Segmentation, pairs, config: SegmentConfig = SegmentConfig()) -> Segmentation:
    """``seg`` with every group of coincident visits (``pairs``, perception.coincide)
    given its joint star, and the travels tied again; said in the notes. With the door
    rule (SegmentConfig.crossed, or its reading alone, door_places) a pair is a group's
    only when the two read one place core (one_core): the door rule's places stand
    closer together."""
    xy = np.array([r.pose[:2] for r in records], dtype=float)
    stars = [v.star for v in seg.visits]
    notes = list(seg.notes)
    if config.crossed is not None or config.door_places or config.door_sites:
        pairs = [(u, t) for u, t in pairs if one_core(seg.visits[u], seg.visits[t])]
    refine = reading_refiner(records, config)      # the route's crossings, built once for every group
    for group in groups_of(pairs, len(seg.visits)):
        star = joint_star(records, seg, group, xy, config, refine)
        if star is None:
            continue
        for v in group:
            stars[v] = star
        notes.append(f"visits {group}: one star read from their coincident scans")
    return tied(xy, [(v.first, v.last, v.core_xy, star) for v, star in zip(seg.visits, stars)], config, notes)
