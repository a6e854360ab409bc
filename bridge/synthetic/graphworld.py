"""Synthetic topological worlds with geometry, and the LPM-mode facts a route produces.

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
world frame, decreasing). :func:`simulate` walks routes through a world and
writes the facts of SPEC section 1: at each visit the dstates are numbered
clockwise starting from the arrival dstate (the one facing along the
direction of travel), headings are integer degrees in the trace's drifting
odometry frame, travel lengths integer centimetres. It also keeps the truth
(true place and rotation of every visit) so a test can score a map.

Why geometry rather than a hand-written star per place: headings (SPEC A7)
and lengths (A6) must be mutually consistent for the abducer to use them, and
deriving stars, headings and lengths from one drawing guarantees that.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Iterator, NamedTuple, Sequence

import numpy as np

from bridge.facts.schema import TRAVEL_LAWS, Dstate, Heading, Observations, Reverse, Travel, TravelLength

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


def _wrap(angle: float) -> float:
    """An angle in radians, wrapped into [0, 2 pi)."""
    wrapped = math.fmod(angle, TWO_PI)
    return wrapped + TWO_PI if wrapped < 0 else wrapped


def _angle_between(a: float, b: float) -> float:
    """Unsigned angle between two directions, radians in [0, pi]."""
    d = abs(_wrap(a - b))
    return min(d, TWO_PI - d)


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
                gap = _wrap(headings[k] - headings[(k + 1) % len(headings)]) if len(headings) > 1 else TWO_PI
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
                ends.append((_wrap(math.atan2(o.y - q.y, o.x - q.x)), law, i))
        tol = math.radians(PAIR_TOLERANCE_DEG)
        candidates = sorted(
            (math.pi - _angle_between(ends[i][0], ends[j][0]), i, j)
            for i in range(len(ends)) for j in range(i + 1, len(ends))
            if math.pi - _angle_between(ends[i][0], ends[j][0]) <= tol)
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
                raw.append((("in", i), _wrap(h + math.pi), "deadend", None, ("out", i)))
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
        parent: dict[tuple[int, int], tuple[int, int]] = {}

        def find(x: tuple[int, int]) -> tuple[int, int]:
            while parent[x] != x:
                parent[x] = parent[parent[x]]
                x = parent[x]
            return x

        def union(x: tuple[int, int], y: tuple[int, int]) -> None:
            rx, ry = find(x), find(y)
            if rx != ry:
                parent[max(rx, ry)] = min(rx, ry)

        for p in places:
            for k in range(len(self.stars[p])):
                parent[(p, k)] = (p, k)
        for p in places:
            for k, d in enumerate(self.stars[p]):
                union((p, k), (p, d.reverse))
        for i in corridors:
            c = self.corridors[i]
            for p in (c.a, c.b):
                union((p, self.leave[(p, i)]), self.step[(p, self.leave[(p, i)])])
        classes: dict[tuple[int, int], set[tuple[int, int]]] = {}
        for node in parent:
            classes.setdefault(find(node), set()).add(node)
        result = [classes[k] for k in sorted(classes)]
        segments_on: dict[tuple[int, int], int] = {}
        for i in corridors:
            c = self.corridors[i]
            root = find((c.a, self.leave[(c.a, i)]))
            segments_on[root] = segments_on.get(root, 0) + 1
        for cls in result:
            on = [p for p, _ in cls]
            # a path is a chain: each place once (two nodes), one segment fewer than places
            if len(on) != 2 * len(set(on)) or segments_on.get(find(min(cls)), 0) >= len(set(on)):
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


# --------------------------------------------------------------------- runs
@dataclass(frozen=True)
class Run:
    """Facts of one or more traces through a world, with their ground truth.

    ``place_of[v]`` is the true place of visit v, ``offset_of[v]`` the star
    index (of :attr:`GraphWorld.stars`) of the visit's dstate 0, so dstate I
    of v is star dstate ``(I + offset_of[v]) % K``. ``trace_of[v]`` is the
    trace (robot) of visit v, ``frames_deg[t]`` the rotation of trace t's
    odometry frame against the world frame.
    """

    obs: Observations
    place_of: tuple[int, ...]
    offset_of: tuple[int, ...]
    trace_of: tuple[int, ...]
    frames_deg: tuple[float, ...]
    routes: tuple[tuple[int, ...], ...]

    def first_visit(self) -> dict[int, int]:
        """True place -> its first visit (the SPEC name of the place)."""
        first: dict[int, int] = {}
        for v, p in enumerate(self.place_of):
            first.setdefault(p, v)
        return first

    def true_place_names(self) -> dict[int, int]:
        """Visit -> the SPEC name of its true place (the place's first visit)."""
        first = self.first_visit()
        return {v: first[p] for v, p in enumerate(self.place_of)}

    def true_rotations(self) -> dict[int, int]:
        """Visit -> the SPEC rotation R against its place's first visit P: dstate
        I of the visit is dstate (I + R) mod K of P."""
        first = self.first_visit()
        out: dict[int, int] = {}
        for v, p in enumerate(self.place_of):
            out[v] = (self.offset_of[v] - self.offset_of[first[p]]) % self.obs_star_sizes[v]
        return out

    @cached_property
    def obs_star_sizes(self) -> tuple[int, ...]:
        """Number of dstates of each visit."""
        sizes = [0] * len(self.place_of)
        for d in self.obs.dstates:
            sizes[d.visit] += 1
        return tuple(sizes)


def simulate(world: GraphWorld, routes: Sequence[Sequence[int]], *,
             start_headings: Sequence[float | None] | None = None,
             frames_deg: Sequence[float] | None = None,
             schedule: Sequence[int] | str = "sequential",
             drift_deg_per_travel: float = 3.0, length_noise: float = 0.05,
             heading_noise_deg: float = 1.0, seed: int = 0) -> Run:
    """Walk ``routes`` (one per trace) through ``world`` and write their facts.

    A route is the list of places visited in order; consecutive places must
    be joined by a corridor. Traces get their own odometry frames: trace 0 the
    world frame, later traces a random rotation (or ``frames_deg``).
    ``start_headings[t]`` (radians, world frame) picks dstate 0 of the trace's
    first visit as the dstate nearest to it; ``None`` means the direction of the
    trace's first travel.

    ``schedule`` orders the visits of all traces into one numbering:
    ``"sequential"`` (trace after trace: a kidnap, or robots one after the
    other), ``"round_robin"`` (concurrent robots taking turns; their travels
    become ``travel/4``), or an explicit list of trace indices, one per visit.

    Noise model, all drawn from ``numpy.random.default_rng(seed)``: the
    heading drift of a trace is a Gaussian random walk with standard deviation
    ``drift_deg_per_travel`` per travel; each heading also gets Gaussian noise
    of ``heading_noise_deg``, clipped so that the clockwise order and distinct
    integer headings survive rounding; each travel length is the true length
    times ``1 + u`` with ``u`` uniform in [-length_noise, +length_noise].
    """
    routes = tuple(tuple(int(p) for p in r) for r in routes)
    if not routes or any(len(r) == 0 for r in routes):
        raise ValueError("need at least one route, each with at least one place")
    for t, r in enumerate(routes):
        for p in r:
            if not 0 <= p < len(world.places):
                raise ValueError(f"route {t}: place {p} does not exist")
        for k in range(len(r) - 1):
            world.corridor_between(r[k], r[k + 1])
    if not 0 <= length_noise < 1:
        raise ValueError(f"length_noise must be in [0, 1), got {length_noise}")
    order = _schedule(routes, schedule)
    rng = np.random.default_rng(seed)
    if frames_deg is None:
        frames = [0.0] + [float(rng.uniform(0.0, 360.0)) for _ in routes[1:]]
    else:
        if len(frames_deg) != len(routes):
            raise ValueError("frames_deg needs one frame per route")
        frames = [float(f) for f in frames_deg]
    if start_headings is None:
        start_headings = [None] * len(routes)
    if len(start_headings) != len(routes):
        raise ValueError("start_headings needs one entry per route")

    obs = Observations()
    place_of: list[int] = []
    offset_of: list[int] = []
    trace_of: list[int] = []
    position = [0] * len(routes)        # index into the route of the next visit
    drift = [0.0] * len(routes)         # accumulated heading drift, degrees
    pending: list[tuple[int, int, int] | None] = [None] * len(routes)  # (visit, local dstate, arrival star idx)

    for v, t in enumerate(order):
        route, k = routes[t], position[t]
        p = route[k]
        star = world.stars[p]
        size = len(star)
        if k == 0:
            aim = start_headings[t]
            if aim is None:
                aim = (_heading_towards(world, p, route[1]) if len(route) > 1 else star[0].heading)
            offset = min(range(size), key=lambda i: (_angle_between(star[i].heading, aim), i))
        else:
            src_visit, src_dstate, arrival = pending[t]  # type: ignore[misc]
            offset = arrival
            obs.travels.append(Travel(src_visit, src_dstate, v, 0))
        place_of.append(p)
        offset_of.append(offset)
        trace_of.append(t)
        local = [star[(offset + i) % size] for i in range(size)]
        for i, d in enumerate(local):
            obs.dstates.append(Dstate(v, i, d.law))
        for i, d in enumerate(local):
            obs.reverses.append(Reverse(v, i, (d.reverse - offset) % size))
        for i, deg in enumerate(_noisy_headings(local, frames[t] + drift[t], heading_noise_deg, rng)):
            obs.headings.append(Heading(v, i, deg))
        if k + 1 < len(route):
            c = world.corridor_between(p, route[k + 1])
            out = world.leave[(p, c)]
            _, arrival = world.step[(p, out)]
            pending[t] = (v, (out - offset) % size, arrival)
            u = float(rng.uniform(-length_noise, length_noise)) if length_noise > 0 else 0.0
            cm = max(1, int(round(world.corridors[c].length * 100.0 * (1.0 + u))))
            obs.lengths.append(TravelLength(v, cm))
            drift[t] += float(rng.normal(0.0, drift_deg_per_travel)) if drift_deg_per_travel > 0 else 0.0
        position[t] += 1
    obs.travels.sort()
    return Run(obs, tuple(place_of), tuple(offset_of), tuple(trace_of), tuple(frames), routes)


def _schedule(routes: tuple[tuple[int, ...], ...], schedule: Sequence[int] | str) -> list[int]:
    """The trace of each visit, in numbering order."""
    if schedule == "sequential":
        return [t for t, r in enumerate(routes) for _ in r]
    if schedule == "round_robin":
        left = [len(r) for r in routes]
        order: list[int] = []
        while any(left):
            for t in range(len(routes)):
                if left[t]:
                    order.append(t)
                    left[t] -= 1
        return order
    if isinstance(schedule, str):
        raise ValueError(f"schedule must be 'sequential', 'round_robin' or a list of trace indices, got {schedule!r}")
    order = [int(t) for t in schedule]
    for t, r in enumerate(routes):
        if order.count(t) != len(r):
            raise ValueError(f"schedule lists trace {t} {order.count(t)} times, its route has {len(r)} visits")
    if len(order) != sum(len(r) for r in routes):
        raise ValueError("schedule names a trace that does not exist")
    return order


def _heading_towards(world: GraphWorld, p: int, q: int) -> float:
    """World heading (radians) of the corridor from ``p`` to ``q``."""
    return world.stars[p][world.leave[(p, world.corridor_between(p, q))]].heading


def _noisy_headings(local: Sequence[StarDstate], offset_deg: float, noise_deg: float,
                    rng: np.random.Generator) -> list[int]:
    """Integer headings (degrees 0..359) of a visit's dstates in its odometry frame.

    Noise is clipped to less than half the smallest gap minus one degree, so
    the rounded headings keep the clockwise order and stay distinct.
    """
    size = len(local)
    true = [math.degrees(d.heading) + offset_deg for d in local]
    if size > 1:
        gaps = [math.degrees(_wrap(local[i].heading - local[(i + 1) % size].heading)) for i in range(size)]
        clip = max(0.0, min(gaps) / 2.0 - 1.0)
    else:
        clip = 0.0
    noise = rng.normal(0.0, noise_deg, size) if noise_deg > 0 else np.zeros(size)
    return [int(round(a + float(np.clip(n, -clip, clip)))) % 360 for a, n in zip(true, noise)]


def route_facts(world: GraphWorld, route: Sequence[int], *, start_heading: float | None = None,
                drift_deg_per_travel: float = 3.0, length_noise: float = 0.05,
                heading_noise_deg: float = 1.0, seed: int = 0) -> Observations:
    """Facts of one trace along ``route`` (see :func:`simulate`)."""
    return simulate(world, [route], start_headings=[start_heading],
                    drift_deg_per_travel=drift_deg_per_travel, length_noise=length_noise,
                    heading_noise_deg=heading_noise_deg, seed=seed).obs


def multi_route_facts(world: GraphWorld, routes: Sequence[Sequence[int]], *,
                      schedule: Sequence[int] | str = "sequential", **kwargs) -> Observations:
    """Facts of several traces (robots or kidnaps) in one numbering (see :func:`simulate`)."""
    return simulate(world, routes, schedule=schedule, **kwargs).obs


# --------------------------------------------------------------------- ACES
ACES_SPACING_M = 20.0


def aces_grid(spacing: float = ACES_SPACING_M) -> GraphWorld:
    """The perfectly symmetric ACES floor: a 3x3 grid of places ``3 * row + col``
    at (col * spacing, row * spacing), all corridors midline and equally long.
    Ground truth: 9 places, 6 paths, 12 segments."""
    places = tuple(Place(col * spacing, row * spacing) for row in range(3) for col in range(3))
    pairs = [(3 * r + c, 3 * r + c + 1) for r in range(3) for c in range(2)]
    pairs += [(3 * r + c, 3 * (r + 1) + c) for r in range(2) for c in range(3)]
    return GraphWorld(places, tuple(corridor(places, a, b) for a, b in pairs), name="aces")


def covering_routes(world: GraphWorld, start: int, travels: int) -> Iterator[tuple[int, ...]]:
    """Every walk of exactly ``travels`` travels from ``start`` that travels every
    corridor at least once, in lexicographic order of place indices."""
    total = len(world.corridors)
    nbrs = [world.neighbours(p) for p in range(len(world.places))]
    walk = [start]
    count = [0] * total

    def extend(left: int, uncovered: int) -> Iterator[tuple[int, ...]]:
        if uncovered > left:
            return
        if left == 0:
            yield tuple(walk)
            return
        here = walk[-1]
        for q in nbrs[here]:
            c = world.corridor_between(here, q)
            count[c] += 1
            walk.append(q)
            yield from extend(left - 1, uncovered - (count[c] == 1))
            walk.pop()
            count[c] -= 1

    yield from extend(travels, total)


def aces_routes(start: int | None = None, travels: int = 14) -> list[tuple[int, ...]]:
    """All ``travels``-travel ACES routes that travel all 12 corridors, from
    ``start`` (a place 0..8) or, when ``None``, from every place in turn.

    Note: a 14-travel covering route cannot start at a corner. The floor has
    four odd-degree places (the edge midpoints 1, 3, 5, 7), so a walk from a
    corner repeats at least 3 corridors (15 travels at least), while a walk
    from an edge midpoint to another one repeats as few as 2 (14 travels:
    580 routes from each midpoint, none from a corner or the centre).
    """
    world = aces_grid()
    starts = range(len(world.places)) if start is None else [start]
    for s in starts:
        if not 0 <= s < len(world.places):
            raise ValueError(f"ACES has places 0..8, not {s}")
    return [r for s in starts for r in covering_routes(world, s, travels)]
