"""The small-scale star read as the corridors a robot could leave a place along.

perception.star reads a star from gateways: constrictions of the medial axis
walked outward from the place's core (Beeson et al., section 4.2).  On a
real front-laser log that reading changes from pass to pass (a gateway is
found on one pass and not on the next, a fragment pairs through the place on
one and ends on the other), and the abducer needs the same star every time.
This reads the same Beeson star, path fragments leaving a place
neighbourhood, from a property that a pass shows reliably: in which
directions a robot-wide tube can go straight out of the place and on along a
corridor.

For every heading (``step_deg`` apart) a ray leaves the centre; the heading
is *open* when every point of the ray from the centre out to the place's
edge (its clearance) plus ``corridor_m`` has clearance (distance to the
nearest cell not known free) of at least ``tube_halfwidth_m``.  Runs of open
headings at least ``min_arc_deg`` wide are the directions of leaving (one
each, the run's middle): a corridor seen from its junction gives a run some
tens of degrees wide; a door into a room or a niche, a run a few degrees wide
or none, since the tube must pass its jambs and then go on as far as along a
corridor.  Two directions nearly opposite (within ``pair_deg`` of 180) are
one fragment through the place, paired most opposite first; every other
direction is a fragment that ends here, its inward dstate pointing the other
way.  Laws are the coarse ones of perception.startidy: midline outward,
deadend inward.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.angles import TAU, angle_diff, wrap_angle
from perception.gateways import Gateway
from perception.grid_rays import GridFrame
from perception.star import DEADEND, MIDLINE, Star, StarDstate


class TubeConfig(NamedTuple):
    """tube_halfwidth_m: half the width of the tube that must get out (the robot, with margin).
    corridor_m: how far beyond the place's edge the tube must go on.
    step_deg: headings tried; min_arc_deg: a run of open headings narrower than this is no way out.
    pair_deg: two directions within this of opposite are one fragment through the place.
    max_edge_m: the place's edge (its centre's clearance) counts at most this far."""

    tube_halfwidth_m: float = 0.3
    corridor_m: float = 2.0
    step_deg: float = 3.0
    min_arc_deg: float = 12.0
    pair_deg: float = 35.0
    max_edge_m: float = 3.0


def open_headings(clearance_m: np.ndarray, frame: GridFrame, centre, config: TubeConfig = TubeConfig()):
    """(headings, open mask): which headings let the tube out of the place at ``centre``."""
    res = frame.resolution
    heads = np.radians(np.arange(0.0, 360.0, config.step_deg))
    rc = frame.to_cell(centre)
    r0, c0 = int(round(float(rc[0]))), int(round(float(rc[1])))
    h, w = clearance_m.shape
    if not (0 <= r0 < h and 0 <= c0 < w):
        return heads, np.zeros(len(heads), dtype=bool)
    edge = min(float(clearance_m[r0, c0]), config.max_edge_m)
    t = np.arange(0.0, edge + config.corridor_m, res * 0.7) / res
    rr = np.round(rc[0] + np.outer(np.sin(heads), t)).astype(int)
    cc = np.round(rc[1] + np.outer(np.cos(heads), t)).astype(int)
    inside = (rr >= 0) & (rr < h) & (cc >= 0) & (cc < w)
    clear = np.where(inside, clearance_m[np.clip(rr, 0, h - 1), np.clip(cc, 0, w - 1)], 0.0)
    return heads, (clear >= config.tube_halfwidth_m).all(axis=1)


def leaving_directions(heads: np.ndarray, open_: np.ndarray, config: TubeConfig = TubeConfig()) -> list[float]:
    """The middle heading of every circular run of open headings at least min_arc_deg wide."""
    n = len(open_)
    if open_.all():
        return []  # open all round: no corridor structure to read (an open floor)
    start = int(np.argmin(open_))
    seq = np.roll(open_, -start)
    out, i = [], 0
    need = max(1, int(math.ceil(config.min_arc_deg / config.step_deg)))
    while i < n:
        if not seq[i]:
            i += 1
            continue
        j = i
        while j + 1 < n and seq[j + 1]:
            j += 1
        if j - i + 1 >= need:
            out.append(float(wrap_angle(heads[(start + (i + j) // 2) % n] + (0.0 if (i + j) % 2 == 0
                                                                              else math.radians(config.step_deg) / 2))))
        i = j + 1
    return out


def _pairs(directions: list[float], pair_deg: float) -> dict[int, int]:
    """Directions paired as through fragments: the most nearly opposite pair first."""
    cands = sorted((math.pi - angle_diff(a, b), i, j) for i, a in enumerate(directions)
                   for j, b in enumerate(directions) if i < j)
    partner: dict[int, int] = {}
    for off, i, j in cands:
        if off <= math.radians(pair_deg) and i not in partner and j not in partner:
            partner[i], partner[j] = j, i
    return partner


def tube_star(clearance_m: np.ndarray, frame: GridFrame, centre, arrival_heading: float | None = None,
              config: TubeConfig = TubeConfig()) -> Star:
    """The star at ``centre`` (module docstring), numbered clockwise from the dstate nearest
    the arrival heading (else from the first direction found)."""
    heads, open_ = open_headings(clearance_m, frame, centre, config)
    dirs = leaving_directions(heads, open_, config)
    partner = _pairs(dirs, config.pair_deg)
    items: list[tuple[float, str, bool, int, int]] = []  # heading, law, outward, direction, reverse key
    for i, a in enumerate(dirs):
        items.append((a, MIDLINE, True, i, partner.get(i, -1 - i)))
        if i not in partner:
            items.append((float(wrap_angle(a + math.pi)), DEADEND, False, -1 - i, i))
    if not items:
        return Star((), (float(centre[0]), float(centre[1])), ())
    start = arrival_heading if arrival_heading is not None else items[0][0]
    start = min((it[0] for it in items), key=lambda hd: angle_diff(hd, start))
    order = sorted(range(len(items)), key=lambda k: ((start - items[k][0]) % TAU, k))
    pos = {items[k][3]: n for n, k in enumerate(order)}
    frag = {}
    gateways = []
    dstates = []
    for k in order:
        heading, law, outward, key, rev = items[k]
        owner = key if outward else rev
        frag.setdefault(min(owner, partner.get(owner, owner)), len(frag))
        point = (centre[0] + math.cos(heading), centre[1] + math.sin(heading))
        gw = Gateway(point, (point, point), heading, config.tube_halfwidth_m, True, -1, -1)
        if outward:
            gateways.append(gw)
        dstates.append(StarDstate(float(heading), law, pos[rev], gw, outward,
                                  frag[min(owner, partner.get(owner, owner))]))
    return Star(tuple(dstates), (float(centre[0]), float(centre[1])), tuple(gateways))
