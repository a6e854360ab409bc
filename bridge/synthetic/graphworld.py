"""Synthetic topological worlds with geometry: places, corridors, stars and truth.

A :class:`GraphWorld` is a set of places (x, y in metres) joined by corridors
(straight segments with a true length in metres), independent of any
simulator. The small-scale star of every place is derived from its corridors
the way a local perceptual model would show it:

* two corridors leaving a place in roughly opposite directions (within
  :data:`PAIR_TOLERANCE_DEG` of 180 degrees) form one *through* fragment: two
  dstates, both travelable;
* an unpaired corridor forms a *terminating* fragment: the outward dstate is
  travelable, the inward one (heading + 180 degrees) has law ``deadend``.

Dstates of a star are kept in clockwise order (true headings, radians in the
world frame, decreasing). :func:`bridge.synthetic.graphrun.simulate` walks
routes through a world and writes their facts; :mod:`bridge.synthetic.acesgrid`
draws the ACES floor and its covering routes.

Why geometry rather than a hand-written star per place: headings (SPEC A7)
and lengths (A6) must be mutually consistent for the abducer to use them, and
deriving stars, headings and lengths from one drawing guarantees that.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import NamedTuple, Sequence

import networkx as nx

from bridge.facts.schema import TRAVEL_LAWS
from perception.angles import angle_diff

#: Two corridors pair into one through fragment when the angle between them is
#: within this many degrees of 180.
PAIR_TOLERANCE_DEG = 30.0
#: Smallest angle (degrees) allowed between two dstates of one star, so that
#: rounded, noisy headings keep the clockwise order and stay distinct.
MIN_SEPARATION_DEG = 4.0

TWO_PI = 2.0 * math.pi


class Place(NamedTuple):
    """A place neighbourhood at (x, y), metres, world frame."""

    x: float
    y: float


class Corridor(NamedTuple):
    """A straight corridor between places ``a`` and ``b``.

    ``length`` is the true travel length in metres (at least the straight-line
    distance; ``None`` in :func:`corridor` means exactly that distance).
    ``law_a`` is the control law for leaving ``a`` along it, ``law_b`` for
    leaving ``b``: ``midline``, ``leftwall`` or ``rightwall``.
    """

    a: int
    b: int
    length: float
    law_a: str = "midline"
    law_b: str = "midline"


class StarDstate(NamedTuple):
    """One true dstate of a place's star.

    ``heading`` in radians [0, 2 pi), world frame. ``corridor`` is the index of
    the corridor it leaves along, or ``None`` for the inward dstate of a
    terminating fragment (law ``deadend``). ``reverse`` is the star index of
    the other direction of its fragment.
    """

    heading: float
    law: str
    corridor: int | None
    reverse: int


class Truth(NamedTuple):
    """Ground-truth counts of a map.

    ``num_paths`` counts the A4 classes of the SPEC (untravelled fragments are
    paths of their own), ``num_paths_with_segment`` only paths with at least
    one segment, as ``map.json`` counts them.
    """

    num_places: int
    num_paths: int
    num_paths_with_segment: int
    num_segments: int


def wrap_2pi(angle: float) -> float:
    """An angle in radians, wrapped into [0, 2 pi)."""
    wrapped = math.fmod(angle, TWO_PI)
    return wrapped + TWO_PI if wrapped < 0 else wrapped


def corridor(places: Sequence[Place], a: int, b: int, length: float | None = None,
             law_a: str = "midline", law_b: str = "midline") -> Corridor:
    """A corridor between places ``a`` and ``b``; its length defaults to their distance."""
    if length is None:
        length = math.dist(places[a], places[b])
    return Corridor(a, b, float(length), law_a, law_b)


@dataclass(frozen=True)
class GraphWorld:
    """Places and corridors; stars, travel outcomes and truth are derived.

    Construction validates the drawing: corridor ends exist, no self-loops,
    no two corridors between the same places, travelable control laws, a
    positive length not shorter than the straight-line distance, at least
    :data:`MIN_SEPARATION_DEG` between any two dstates of a star, and no
    circular path (SPEC A5 holds in the truth).
    """

    places: tuple[Place, ...]
    corridors: tuple[Corridor, ...]
    name: str = "graphworld"

    def __post_init__(self) -> None:
        object.__setattr__(self, "places", tuple(Place(float(p[0]), float(p[1])) for p in self.places))
        object.__setattr__(self, "corridors", tuple(Corridor(*c) for c in self.corridors))
        seen: set[frozenset[int]] = set()
        n = len(self.places)
        for i, c in enumerate(self.corridors):
            if not (0 <= c.a < n and 0 <= c.b < n):
                raise ValueError(f"corridor {i} {c}: place index out of range 0..{n - 1}")
            if c.a == c.b:
                raise ValueError(f"corridor {i} {c}: joins a place to itself")
            key = frozenset((c.a, c.b))
            if key in seen:
                raise ValueError(f"corridor {i} {c}: a second corridor between places {c.a} and {c.b}")
            seen.add(key)
            for law in (c.law_a, c.law_b):
                if law not in TRAVEL_LAWS:
                    raise ValueError(f"corridor {i} {c}: control law {law!r} is not one of {sorted(TRAVEL_LAWS)}")
            straight = math.dist(self.places[c.a], self.places[c.b])
            if not c.length > 0 or c.length < straight - 1e-9:
                raise ValueError(f"corridor {i} {c}: length must be positive and at least the "
                                 f"straight-line distance {straight:.3f} m")
        for p, star in enumerate(self.stars):
            headings = [d.heading for d in star]
            for k in range(len(headings)):
                gap = wrap_2pi(headings[k] - headings[(k + 1) % len(headings)]) if len(headings) > 1 else TWO_PI
                if math.degrees(gap) < MIN_SEPARATION_DEG:
                    raise ValueError(f"place {p}: dstates {k} and {(k + 1) % len(headings)} are only "
                                     f"{math.degrees(gap):.1f} deg apart (need {MIN_SEPARATION_DEG})")
        self._path_classes(range(len(self.corridors)))  # raises on a circular path

    # ----------------------------------------------------------------- stars
    @cached_property
    def stars(self) -> tuple[tuple[StarDstate, ...], ...]:
        """The star of every place: its dstates in clockwise order."""
        return tuple(self._star(p) for p in range(len(self.places)))

    def _star(self, p: int) -> tuple[StarDstate, ...]:
        ends: list[tuple[float, str, int]] = []  # (heading, law, corridor) leaving p
        for i, c in enumerate(self.corridors):
            if p in (c.a, c.b):
                other, law = (c.b, c.law_a) if c.a == p else (c.a, c.law_b)
                q, o = self.places[p], self.places[other]
                ends.append((wrap_2pi(math.atan2(o.y - q.y, o.x - q.x)), law, i))
        tol = math.radians(PAIR_TOLERANCE_DEG)
        candidates = sorted(
            (math.pi - angle_diff(ends[i][0], ends[j][0]), i, j)
            for i in range(len(ends)) for j in range(i + 1, len(ends))
            if math.pi - angle_diff(ends[i][0], ends[j][0]) <= tol)
        partner: dict[int, int] = {}
        for _, i, j in candidates:
            if i not in partner and j not in partner:
                partner[i], partner[j] = j, i
        # each dstate: (id, heading, law, corridor, id of its reverse)
        raw: list[tuple[tuple[str, int], float, str, int | None, tuple[str, int]]] = []
        for i, (h, law, c) in enumerate(ends):
            if i in partner:
                raw.append((("out", i), h, law, c, ("out", partner[i])))
            else:
                raw.append((("out", i), h, law, c, ("in", i)))
                raw.append((("in", i), wrap_2pi(h + math.pi), "deadend", None, ("out", i)))
        raw.sort(key=lambda r: (-r[1], r[0]))
        position = {r[0]: pos for pos, r in enumerate(raw)}
        return tuple(StarDstate(h, law, c, position[rev]) for _, h, law, c, rev in raw)

    @cached_property
    def leave(self) -> dict[tuple[int, int], int]:
        """(place, corridor) -> star index of the dstate leaving the place along it."""
        return {(p, d.corridor): k for p, star in enumerate(self.stars)
                for k, d in enumerate(star) if d.corridor is not None}

    @cached_property
    def step(self) -> dict[tuple[int, int], tuple[int, int]]:
        """(place, dstate) -> (place, dstate) the travel along it arrives at (star indices).

        The arrival dstate faces along the direction of travel: it is the
        reverse of the dstate that leaves the arrival place back along the
        corridor (a ``deadend`` dstate when that corridor ends a fragment).
        """
        out: dict[tuple[int, int], tuple[int, int]] = {}
        for i, c in enumerate(self.corridors):
            for p, q in ((c.a, c.b), (c.b, c.a)):
                back = self.leave[(q, i)]
                out[(p, self.leave[(p, i)])] = (q, self.stars[q][back].reverse)
        return out

    def corridor_between(self, p: int, q: int) -> int:
        """Index of the corridor joining places ``p`` and ``q`` (ValueError if none)."""
        try:
            return self._corridor_index[frozenset((p, q))]
        except KeyError:
            raise ValueError(f"no corridor joins places {p} and {q}") from None

    @cached_property
    def _corridor_index(self) -> dict[frozenset[int], int]:
        return {frozenset((c.a, c.b)): i for i, c in enumerate(self.corridors)}

    def neighbours(self, p: int) -> list[int]:
        """Places one corridor away from ``p``, ascending."""
        return sorted(c.b if c.a == p else c.a for c in self.corridors if p in (c.a, c.b))

    # ----------------------------------------------------------------- truth
    def _path_classes(self, corridors: Sequence[int] | range,
                      places: Sequence[int] | None = None) -> list[set[tuple[int, int]]]:
        """A4 classes over the stars of ``places`` joined by the given corridors.

        Raises ValueError when a path would visit a place twice (A5).
        """
        if places is None:
            places = range(len(self.places))
        joined = nx.Graph()
        joined.add_edges_from(((p, k), (p, d.reverse))
                              for p in places for k, d in enumerate(self.stars[p]))
        for i in corridors:
            c = self.corridors[i]
            for p in (c.a, c.b):
                joined.add_edge((p, self.leave[(p, i)]), self.step[(p, self.leave[(p, i)])])
        result = sorted((set(c) for c in nx.connected_components(joined)), key=min)
        class_of = {node: min(cls) for cls in result for node in cls}
        segments_on: dict[tuple[int, int], int] = {}
        for i in corridors:
            c = self.corridors[i]
            root = class_of[(c.a, self.leave[(c.a, i)])]
            segments_on[root] = segments_on.get(root, 0) + 1
        for cls in result:
            on = [p for p, _ in cls]
            # a path is a chain: each place once (two nodes), one segment fewer than places
            if len(on) != 2 * len(set(on)) or segments_on.get(min(cls), 0) >= len(set(on)):
                raise ValueError(f"world {self.name!r}: a path passes through a place twice or "
                                 f"is circular (places {sorted(set(on))}); SPEC A5 forbids it")
        return result

    def truth(self) -> Truth:
        """Ground truth of the whole world (every corridor a segment)."""
        return self.observed_truth([list(range(len(self.places)))], _all=True)

    def observed_truth(self, routes: Sequence[Sequence[int]], *, _all: bool = False) -> Truth:
        """Ground truth of what the routes saw: the places they visit (with their
        whole stars) and the corridors they travel."""
        if _all:
            places, used = list(range(len(self.places))), list(range(len(self.corridors)))
        else:
            places = sorted({p for r in routes for p in r})
            used = sorted({self.corridor_between(r[k], r[k + 1]) for r in routes for k in range(len(r) - 1)})
        classes = self._path_classes(used, places)
        travelled = {(p, self.leave[(p, i)]) for i in used for p in (self.corridors[i].a, self.corridors[i].b)}
        with_segment = sum(1 for cls in classes if cls & travelled)
        return Truth(len(places), len(classes), with_segment, len(used))
