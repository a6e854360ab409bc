"""A metrical layout of a topological map, relaxed from travel lengths and headings.

The SSH metrical level places the topological map in one global frame
(Beeson et al., section 2, and Kuipers and Byun's patchwork map). Here every
travel is a measurement: leaving place P along a dstate at odometry heading
h (degrees) and travelling L cm puts its arrival place Q at
``pos(P) + L * (cos h, sin h)``. Each trace has its own odometry frame; a trace
is turned into the frame of the first trace through the dstate headings of a
place both have seen. The positions then come from linear least squares over
all travels with the first place fixed at the origin (numpy.linalg.lstsq), so
the strain of inconsistent measurements is spread over the whole map.
Travels without a length count as 1 m; places reached by no measurement stay
where their component's first place is.

With ``anchors`` (the measured centre of each visit, metres, in its trace's
odometry frame) every connected part of the layout is moved so that its first
place sits where that place was measured (turned by its trace's frame): the
layout is then in the first trace's odometry frame, so it lines up with the
robot's path, a log's occupancy or a simulated world, and the parts a replay
could not join by travels no longer pile up at the origin.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import networkx as nx
import numpy as np

from bridge.abduce.topomap import TopoMap
from bridge.facts.schema import Observations


class Layout(NamedTuple):
    """Place positions (metres) and the rotation of each trace's frame (radians)."""

    positions: dict[int, tuple[float, float]]
    trace_frames: dict[int, float]
    visit_heading_offset: dict[int, float]   # radians: visit frame -> global frame


def _circular_mean(angles: list[float]) -> float:
    return math.atan2(sum(math.sin(a) for a in angles), sum(math.cos(a) for a in angles))


def relax(topo: TopoMap, obs: Observations,
          anchors: dict[int, tuple[float, float]] | None = None) -> Layout:
    """Least-squares positions of the map's places (see the module docstring for ``anchors``)."""
    heading = {(h.visit, h.index): math.radians(h.degrees) for h in obs.headings}
    start = obs.trace_starts()
    visits = obs.visits()
    # Frame of each trace against the first trace, through shared places.
    frames: dict[int, float] = {start[visits[0]]: 0.0} if visits else {}
    for _ in range(len(set(start.values()))):
        for v in visits:
            if v not in topo.place_of:      # a phantom place (misperception)
                continue
            p, tr = topo.place_of[v], start[v]
            if tr in frames or start[p] not in frames:
                continue
            own = sorted(topo.aligned[v]) if v in topo.aligned else range(len(topo.stars[p]))
            seen = [(i, topo.place_dstate(v, i)) for i in own]
            diffs = [heading[(p, d)] - heading[(v, i)]
                     for i, d in seen if (v, i) in heading and (p, d) in heading]
            if diffs:
                frames[tr] = frames[start[p]] + _circular_mean(diffs)
    for tr in set(start.values()):
        frames.setdefault(tr, 0.0)
    offset = {v: frames[start[v]] for v in visits}

    places = topo.places
    index = {p: i for i, p in enumerate(places)}
    lengths = {x.visit: x.cm / 100.0 for x in obs.lengths}
    rows, rhs_x, rhs_y, links = [], [], [], []
    for t in obs.travels:
        if t.visit not in topo.place_of or t.to_visit not in topo.place_of:
            continue
        a, b = index[topo.place_of[t.visit]], index[topo.place_of[t.to_visit]]
        if a == b:
            continue
        h = heading.get((t.visit, t.dstate))
        if h is None:
            continue
        ang = h + offset[t.visit]
        dist = lengths.get(t.visit, 1.0)
        row = np.zeros(len(places))
        row[b], row[a] = 1.0, -1.0
        rows.append(row)
        links.append((a, b))
        rhs_x.append(dist * math.cos(ang))
        rhs_y.append(dist * math.sin(ang))
    anchor = np.zeros(len(places))
    if places:
        anchor[0] = 1.0
    matrix = np.vstack(rows + [anchor]) if rows else anchor[None, :]
    bx = np.array(rhs_x + [0.0])
    by = np.array(rhs_y + [0.0])
    xs = np.linalg.lstsq(matrix, bx, rcond=None)[0] if places else np.zeros(0)
    ys = np.linalg.lstsq(matrix, by, rcond=None)[0] if places else np.zeros(0)
    positions = {p: (float(xs[i]), float(ys[i])) for p, i in index.items()}
    if anchors:
        positions = _anchored(positions, places, links, anchors, offset)
    return Layout(positions, frames, offset)


def _components(n: int, links: list[tuple[int, int]]) -> list[int]:
    """The component (its smallest member) of each of n nodes joined by ``links``."""
    joined = nx.Graph()
    joined.add_nodes_from(range(n))
    joined.add_edges_from(links)
    smallest = {i: min(c) for c in nx.connected_components(joined) for i in c}
    return [smallest[i] for i in range(n)]


def _anchored(positions: dict[int, tuple[float, float]], places: list[int],
              links: list[tuple[int, int]], anchors: dict[int, tuple[float, float]],
              offset: dict[int, float]) -> dict[int, tuple[float, float]]:
    """Each connected part moved so that its first place sits at its measured centre."""
    part = _components(len(places), links)
    shift: dict[int, tuple[float, float]] = {}
    for i, p in enumerate(places):
        if part[i] == i and p in anchors:
            turn = offset.get(p, 0.0)
            ax, ay = anchors[p]
            gx, gy = ax * math.cos(turn) - ay * math.sin(turn), ax * math.sin(turn) + ay * math.cos(turn)
            shift[i] = (gx - positions[p][0], gy - positions[p][1])
    out = {}
    for i, p in enumerate(places):
        dx, dy = shift.get(part[i], (0.0, 0.0))
        out[p] = (positions[p][0] + dx, positions[p][1] + dy)
    return out
