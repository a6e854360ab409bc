"""Ground-truth topology of a world: what maps are scored against.

The format (kept exactly; the bridge scores against it):

- ``GroundTruth(places, segments)``;
- ``places``: a tuple of ``TruePlace(id, x, y, star)``, ``star`` a tuple of
  ``TrueDstate(heading, law, reverse)``: heading in radians CCW in the world
  frame, law one of midline|leftwall|rightwall|deadend|none, reverse the index
  of its partner in the star. Stars are listed CLOCKWISE (headings decreasing).
- ``segments``: a tuple of ``(place_a, dstate_a, place_b, dstate_b)``: leaving
  place_a along dstate_a arrives at place_b on dstate_b (facing along it).
  Each undirected segment is listed once.

Star semantics (SPEC section 1; Beeson et al. 2005, section 4.3): a path
fragment continuing through the place gives two dstates, both travelable; a
fragment ending at the place gives its outward dstate (travelable) and its
inward one (deadend, or none in open space).
"""
from __future__ import annotations

import math
from typing import Iterable, NamedTuple, Sequence

import networkx as nx
import numpy as np

from perception.angles import TAU, angle_diff

from .laws import BUILDING_BAND, LawBand, geometric_law, inward_law


class TrueDstate(NamedTuple):
    heading: float  # radians CCW, world frame
    law: str        # midline|leftwall|rightwall|deadend|none
    reverse: int    # index of its partner in the star


class TruePlace(NamedTuple):
    id: int
    x: float
    y: float
    star: tuple[TrueDstate, ...]


class GroundTruth(NamedTuple):
    places: tuple[TruePlace, ...]
    segments: tuple[tuple[int, int, int, int], ...]

    def num_segments(self) -> int:
        return num_segments(self)

    def num_paths(self, untravelled: bool = False) -> int:
        return num_paths(self, untravelled)

    def place_at(self, x: float, y: float, radius: float = 1.5) -> int | None:
        """The true place within ``radius`` m of (x, y) (the nearest), or None:
        what the robot's true pose at a stop says it reached, for scoring."""
        if not self.places:
            return None
        d, pid = min((math.hypot(p.x - x, p.y - y), p.id) for p in self.places)
        return pid if d <= radius else None

    def dstate_at(self, place: int, heading: float) -> int:
        """The dstate of a place closest to a world-frame heading."""
        return star_index(self.places[place].star, heading)

    def to_dict(self) -> dict:
        return {"places": [{"id": p.id, "x": p.x, "y": p.y,
                            "star": [{"heading": d.heading, "law": d.law, "reverse": d.reverse}
                                     for d in p.star]} for p in self.places],
                "segments": [list(s) for s in self.segments]}

    @classmethod
    def from_dict(cls, data: dict) -> "GroundTruth":
        places = tuple(TruePlace(int(p["id"]), float(p["x"]), float(p["y"]),
                                 tuple(TrueDstate(float(d["heading"]), str(d["law"]), int(d["reverse"]))
                                       for d in p["star"])) for p in data["places"])
        segs = tuple(tuple(int(v) for v in s) for s in data["segments"])
        return cls(places, segs)  # type: ignore[arg-type]


def num_segments(truth: GroundTruth) -> int:
    """Undirected segments (each listed once)."""
    return len({tuple(sorted([(a, da), (b, db)])) for a, da, b, db in truth.segments})


def path_classes(truth: GroundTruth) -> list[set[tuple[int, int]]]:
    """SPEC A4 paths: classes of (place, dstate) nodes joined by travel and by reverse."""
    joined = nx.Graph()
    joined.add_edges_from(((p.id, i), (p.id, d.reverse))
                          for p in truth.places for i, d in enumerate(p.star))
    joined.add_edges_from(((a, da), (b, db)) for a, da, b, db in truth.segments)
    return [set(c) for c in nx.connected_components(joined)]


def num_paths(truth: GroundTruth, untravelled: bool = False) -> int:
    """Paths with at least one segment (as map.json counts them); with
    ``untravelled``, fragments no segment joins count too (as the preference does)."""
    on_segment = {(a, da) for a, da, _, _ in truth.segments} | {(b, db) for _, _, b, db in truth.segments}
    return sum(1 for c in path_classes(truth) if untravelled or c & on_segment)


def clockwise_star(entries: Iterable[tuple[float, str, float]]) -> tuple[TrueDstate, ...]:
    """A star from ``(heading, law, partner_heading)`` entries, sorted clockwise
    (headings decreasing from the largest in [0, 2 pi)), reverse by partner heading."""
    items = sorted(((h % TAU, law, ph % TAU) for h, law, ph in entries), key=lambda e: -e[0])
    heads = [h for h, _, _ in items]

    def index(h: float) -> int:
        diffs = [angle_diff(h, g) for g in heads]
        return int(np.argmin(diffs))

    return tuple(TrueDstate(h, law, index(ph)) for h, law, ph in items)


def star_index(star: Sequence[TrueDstate], heading: float) -> int:
    """The dstate of a star closest in heading."""
    return int(np.argmin([angle_diff(heading, d.heading) for d in star]))


def _among(h: float, pool: Sequence[float], tol: float = 1e-3) -> bool:
    return any(angle_diff(h, g) < tol for g in pool)


def _partner(h: float, pool: Sequence[float], tol: float) -> float | None:
    """The heading of ``pool`` nearest to the opposite of ``h``, if within ``tol``."""
    opp = (h + math.pi) % TAU
    best = min(((angle_diff(opp, g), g) for g in pool), default=None)
    return best[1] if best is not None and best[0] < tol else None


def outward_headings(nodes: Sequence[tuple[float, float]],
                     edges: Iterable[tuple[int, int]]) -> dict[int, list[float]]:
    """For each node, the headings (radians) of the straight edges leaving it.

    >>> outward_headings([(0, 0), (1, 0)], [(0, 1)])
    {0: [0.0], 1: [3.141592653589793]}
    """
    headings: dict[int, list[float]] = {i: [] for i in range(len(nodes))}
    for a, b in edges:
        (ax, ay), (bx, by) = nodes[a], nodes[b]
        h = math.atan2(by - ay, bx - ax)
        headings[a].append(h)
        headings[b].append(h + math.pi)
    return headings


def truth_from_graph(walls: np.ndarray, nodes: Sequence[tuple[float, float]],
                     edges: Sequence[tuple[int, int]],
                     fragments: dict[int, Sequence[float]] | None = None,
                     pair_tol: float = 1e-3, band: LawBand = BUILDING_BAND) -> GroundTruth:
    """Ground truth of a world whose places are ``nodes`` joined by straight
    ``edges`` (segments). At each node, every edge gives an outward dstate;
    two outward headings within ``pair_tol`` radians of opposite are one
    fragment continuing through the place (default 1e-3: exactly straight,
    the right-angled worlds; a world with bent junctions passes the bend it
    calls straight); an outward heading with no such partner gives the
    inward dstate of a fragment ending there, at its opposite heading.
    ``fragments`` adds untravelled outward headings at a node (a fragment
    no segment uses). Laws come from the geometry
    (:func:`sim.laws.geometric_law` with ``band``, default the building's;
    an inward dstate by :func:`sim.laws.inward_law`, never travelable);
    the band names the laws only: places, stars' headings and reverses,
    segments and paths come from the graph alone."""
    headings = outward_headings(nodes, edges)
    for n, extra in (fragments or {}).items():
        headings[n].extend(extra)
    places = []
    for i, (x, y) in enumerate(nodes):
        outs = [h % TAU for h in headings[i]]
        entries = []
        seen: list[float] = []
        for h in outs:
            if _among(h, seen):
                continue
            seen.append(h)
            partner = _partner(h, [g for g in outs if not _among(g, [h])], pair_tol)
            if partner is None:                # the fragment ends here: its inward dstate
                opp = (h + math.pi) % TAU
                seen.append(opp)
                entries.append((h, geometric_law(walls, x, y, h, band=band), opp))
                entries.append((opp, inward_law(walls, x, y, opp, band=band), h))
            else:
                entries.append((h, geometric_law(walls, x, y, h, band=band), partner))
        places.append(TruePlace(i, float(x), float(y), clockwise_star(entries)))
    segs = []
    for a, b in edges:
        (ax, ay), (bx, by) = nodes[a], nodes[b]
        h = math.atan2(by - ay, bx - ax)
        segs.append((a, star_index(places[a].star, h), b, star_index(places[b].star, h)))
    return GroundTruth(tuple(places), tuple(segs))
