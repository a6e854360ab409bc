"""One reading of a door junction on every pass of a log (issue 11, session 16;
SegmentConfig.door_sites, off by default).

The door rule's reading (SegmentConfig.door_places) makes a place of a stay in front
of a door the route goes through somewhere in the log (docs/log-truth.md: the
corridor point in front of a room's door the robot drives into is a junction). But
it reads each stay's star on its own, so the door is a fragment only where that
stay's LPM shows the door's gateway, and a pass that drives by the door without a
stay of the detector makes no visit there at all: the junction is a visit on some
passes and not on others, and its stars disagree (issue 11, session 15: the largest
cause of the develop logs' lost true segments).

A replay has the whole log, so the junction can be read once for every pass:

1. Door sites: the centres of the visits that only the crossed doors make places
   (``door_front`` gave their centre), those within ``door_join_m`` of each other one
   site (their mean).
2. Every pass of the route within DOOR_SITE_M of a site that no visit's records
   overlap (it drove by without a stay) is a visit of the site too, its records the
   pass's within DOOR_SITE_M; every visit whose centre is within DOOR_SITE_M of the
   site is one of its members too.
3. One star per site: every scan of every member's stay (gather rule), one LPM at
   the site, the crossed doors opened, tidied, repaired by every member's arrival
   and departure (as perception.jointstar reads coincident visits), and given to
   every member, the site as each member's centre. A drive-by
   pass the joint star leaves untied is no visit (SPEC section 1: every travel tied
   to a dstate at both ends); an existing member left untied keeps its own star; a
   site whose joint star is no place adds no visit and changes none.

Positions in metres in the log's frame. Imports nothing from bridge or sim.
"""
from __future__ import annotations

import math

import numpy as np

from perception.crossed import CrossedConfig, RouteCrossings, with_crossed_doors
from perception.detector import star_from_scans
from perception.segconfig import SegmentConfig
from perception.star import Star
from perception.startidy import dstate_near, tidy_star, with_travel_dstate
from perception.stays import end_headings, motion_heading, pass_ends, stay_indices

#: A pass of the route this close to a door site (m) drives by it; and a visit whose centre is
#: this close is the site's (a door front stands on the corridor's axis: a pass along a 2 m
#: corridor is within 1 m of it). Members within same_place_m, keeping their own centres, were
#: measured worse on Intel (same-place recall 0.50 -> 0.47; issue 11, session 16).
DOOR_SITE_M = 1.0


def sites_of(fronts, join_m: float) -> list[tuple[float, float]]:
    """Door sites: the door-front centres ``fronts`` ((x, y), route order) grouped, each
    joining the first site whose first front is within ``join_m``; a site's centre is the
    mean of its fronts."""
    groups: list[list[tuple[float, float]]] = []
    for p in fronts:
        home = next((g for g in groups if math.dist(g[0], p) < join_m), None)
        if home is None:
            groups.append([tuple(p)])
        else:
            home.append(tuple(p))
    return [(float(np.mean([p[0] for p in g])), float(np.mean([p[1] for p in g]))) for g in groups]


def drive_bys(xy: np.ndarray, site, visits) -> list[tuple[int, int]]:
    """(first, last) of each pass of the route within DOOR_SITE_M of ``site`` that no
    visit's records (visits: (first, last, centre, star)) overlap."""
    return [(a, b) for a, b in pass_ends(xy, site, DOOR_SITE_M)
            if not any(f <= b and l >= a for f, l, _, _ in visits)]


def _ends(xy: np.ndarray, visits, k: int, window_m: float) -> list[tuple[float, bool]]:
    """(heading, arriving) of visit k's arrival (not the first visit) and departure (not the last)."""
    return end_headings(xy, visits[k][0], visits[k][1], k > 0, k + 1 < len(visits), window_m)


def site_star(records, xy: np.ndarray, visits, members: list[int], site, route: RouteCrossings,
              config: SegmentConfig) -> Star | None:
    """The star of the site read from every scan of its members' stays, the crossed doors
    opened, tidied and repaired by every member's arrival and departure; None when no place."""
    near = sorted({i for k in members for i in stay_indices(xy, visits[k][0], visits[k][1], site, config.gather_m)})
    arrival = motion_heading(xy, visits[members[0]][0], False, config.motion_window_m) if members[0] > 0 else None
    star = star_from_scans([(records[i].scan, records[i].pose) for i in near], site, arrival, config.detector)
    if star is None:
        return None
    star, _ = tidy_star(with_crossed_doors(star, route, config.crossed or CrossedConfig()),
                        math.radians(config.min_separation_deg))
    if not star.is_place():
        return None
    tol = math.radians(config.tie_tolerance_deg)
    for k in members:
        for heading, arriving in _ends(xy, visits, k, config.motion_window_m):
            repaired, _ = with_travel_dstate(star, heading, tol, arriving)
            if repaired.is_place():
                star = repaired
    return star


def _tied_to(star: Star, xy: np.ndarray, visits, k: int, config: SegmentConfig) -> bool:
    """Whether visit k can arrive and leave on ``star``'s dstates."""
    tol = math.radians(config.tie_tolerance_deg)
    return all(dstate_near(star.dstates, h, tol, a) is not None
               for h, a in _ends(xy, visits, k, config.motion_window_m))


def with_door_sites(records, xy: np.ndarray, visits, fronts, route: RouteCrossings | None,
                    config: SegmentConfig, notes: list[str]):
    """``visits`` ((first, last, centre, star), route order) with every door site's drive-by
    passes added as visits and every member of a site given the site's one star and centre
    (the module's steps 1-3), said in ``notes``. ``fronts``: the door-front centres."""
    if route is None or not fronts:
        return visits
    out = list(visits)
    for site in sites_of(fronts, config.door_join_m):
        added = [(a, b, site, None) for a, b in drive_bys(xy, site, out)]
        trial = sorted(out + added, key=lambda v: v[0])
        members = [k for k, v in enumerate(trial) if v[3] is None or math.dist(v[2], site) < DOOR_SITE_M]
        star = site_star(records, xy, trial, members, site, route, config) if members else None
        if star is None:
            continue
        kept = []
        for k, v in enumerate(trial):
            if k not in members:
                kept.append(v)
            elif _tied_to(star, xy, trial, k, config):
                kept.append((v[0], v[1], site, star))
            elif v[3] is not None:
                kept.append(v)
        n_added = sum(1 for v in kept if v[0] in {a for a, _, _, _ in added})
        notes.append(f"door site ({site[0]:.1f}, {site[1]:.1f}): one star for {len(members)} visits, "
                     f"{n_added} drive-by passes added")
        out = kept
    return out
