"""Doors the route crosses: one reading of a doorway for every pass of a log.

Beeson et al. (section 4.2, footnote 1) leave doors as future work: a gateway
into a room is a quasi-static thing, open in one LPM and closed in another,
and their ACES run ignored doors and cubicles. On a recorded log a door is
the commonest reason that one place reads differently from pass to pass: the
gateway rule (perception.gateways) opens no path fragment through a narrow
opening into a room, so on the pass that enters the room the robot's own
motion adds a fragment there (perception.startidy.with_travel_dstate), and
on every pass that drives by the door the place is a plain corridor, no
place at all, or a star with one fragment fewer.

The SSH's large-scale space is made of the robot's travels: a doorway the
robot goes through, at any time of the run, is a path of its large-scale
space (the route makes the room a place); one it never goes through is not
(the paper's ignored doors). So a gateway of an LPM that opens no fragment
opens one, ending at the place, exactly when the recorded route crosses the
gateway's line somewhere in the log: the same answer on every pass, read
from what the log records, not from one pass's view. A replay of a log is
offline perception: the whole route is known before the first visit is read.

Pure geometry; imports nothing from bridge or sim.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.star import Star
from perception.startidy import with_travel_dstate


class CrossedConfig(NamedTuple):
    """reach_m: a door gateway further than this from the place's centre is not the place's
        (a door down the corridor belongs to the place in front of it; docs/log-truth.md:
        doors within about 1.5 m of each other share one junction; 2.5 m, measured on the
        develop logs: more visits, Intel 81 against 75).
    widen_m: the gateway's line is lengthened by this at both ends (pose noise at a door).
    min_opening_m: narrower openings are not doors a robot drives through.
    pair_deg: a door within this of a dstate's heading is that dstate's fragment (or,
        for an inward dstate, the door is where its fragment goes on through the place)."""

    reach_m: float = 1.5
    widen_m: float = 0.1
    min_opening_m: float = 0.5
    pair_deg: float = 45.0


class RouteCrossings:
    """The recorded route as line segments (consecutive poses), asked whether it crosses a line."""

    def __init__(self, xy, cell_m: float = 2.0):
        pts = np.asarray(xy, dtype=float).reshape(-1, 2)
        keep = np.hypot(*np.diff(pts, axis=0).T) > 1e-9 if len(pts) > 1 else np.zeros(0, bool)
        self.a = pts[:-1][keep]
        self.b = pts[1:][keep]
        self.lo = np.minimum(self.a, self.b)
        self.hi = np.maximum(self.a, self.b)

    def crosses(self, p, q) -> bool:
        """Whether some segment of the route crosses the segment p-q (touching counts)."""
        if not len(self.a):
            return False
        p, q = np.asarray(p, dtype=float), np.asarray(q, dtype=float)
        lo, hi = np.minimum(p, q), np.maximum(p, q)
        near = np.all(self.hi >= lo, axis=1) & np.all(self.lo <= hi, axis=1)
        if not near.any():
            return False
        a, b = self.a[near], self.b[near]
        d1 = _orient(p, q, a)
        d2 = _orient(p, q, b)
        d3 = _orient_many(a, b, p)
        d4 = _orient_many(a, b, q)
        return bool(np.any((d1 * d2 <= 0) & (d3 * d4 <= 0)))


def _orient(p, q, r: np.ndarray) -> np.ndarray:
    """Sign of the turn p -> q -> r for each row r."""
    return np.sign((q[0] - p[0]) * (r[:, 1] - p[1]) - (q[1] - p[1]) * (r[:, 0] - p[0]))


def _orient_many(a: np.ndarray, b: np.ndarray, r) -> np.ndarray:
    """Sign of the turn a -> b -> r for each row pair (a, b)."""
    return np.sign((b[:, 0] - a[:, 0]) * (r[1] - a[:, 1]) - (b[:, 1] - a[:, 1]) * (r[0] - a[:, 0]))


def _widened(ends, by: float):
    (x0, y0), (x1, y1) = ends
    n = math.hypot(x1 - x0, y1 - y0)
    if n < 1e-9:
        return (x0, y0), (x1, y1)
    ux, uy = (x1 - x0) / n * by, (y1 - y0) / n * by
    return (x0 - ux, y0 - uy), (x1 + ux, y1 + uy)


def crossed_doors(star: Star, route: RouteCrossings, config: CrossedConfig = CrossedConfig()):
    """The gateways of ``star`` that open no fragment, lie within reach of its centre, are
    wide enough for the robot and whose line the route crosses."""
    out = []
    for g in star.gateways:
        if g.opens_fragment or math.dist(g.point, star.center) > config.reach_m:
            continue
        if 2 * g.clearance_m < config.min_opening_m:
            continue
        if route.crosses(*_widened(g.ends, config.widen_m)):
            out.append(g)
    return out


def with_crossed_doors(star: Star, route: RouteCrossings | None,
                       config: CrossedConfig = CrossedConfig()) -> Star:
    """The star with a path fragment through each door the route crosses (crossed_doors),
    as the robot's own motion through it would give (perception.startidy.with_travel_dstate,
    leaving along the gateway's outward heading): nothing when a fragment already leaves
    within ``pair_deg`` of it; a fragment said to end here whose inward dstate points at the
    door goes through it (a corridor across the place from the door); else a fragment
    ending at the place. ``route`` None: the star unchanged."""
    if route is None:
        return star
    tol = math.radians(config.pair_deg)
    for g in sorted(crossed_doors(star, route, config), key=lambda g: (g.outward_rad, g.point)):
        star, _ = with_travel_dstate(star, g.outward_rad, tol, False, g)
    return star
