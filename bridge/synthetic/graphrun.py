"""Routes walked through a :class:`~bridge.synthetic.graphworld.GraphWorld`, and the
LPM-mode facts they produce.

:func:`simulate` walks routes through a world and writes the facts of SPEC
section 1: at each visit the dstates are numbered clockwise starting from the
arrival dstate (the one facing along the direction of travel), headings are
integer degrees in the trace's drifting odometry frame, travel lengths
integer centimetres. It also keeps the truth (true place and rotation of
every visit) in a :class:`Run` so a test can score a map.
"""
from __future__ import annotations

import math
from dataclasses import dataclass
from functools import cached_property
from typing import Sequence

import numpy as np

from bridge.facts.schema import Dstate, Heading, Observations, Reverse, Travel, TravelLength
from bridge.synthetic.graphworld import GraphWorld, StarDstate, wrap_2pi
from perception.angles import angle_diff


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
    routes = _checked_routes(world, routes)
    if not 0 <= length_noise < 1:
        raise ValueError(f"length_noise must be in [0, 1), got {length_noise}")
    order = _schedule(routes, schedule)
    rng = np.random.default_rng(seed)
    frames = _frames(routes, frames_deg, rng)
    if start_headings is None:
        start_headings = [None] * len(routes)
    if len(start_headings) != len(routes):
        raise ValueError("start_headings needs one entry per route")
    walk = _Walk(world, routes, frames, rng, drift_deg_per_travel=drift_deg_per_travel,
                 length_noise=length_noise, heading_noise_deg=heading_noise_deg)
    for v, t in enumerate(order):
        walk.visit(v, t, start_headings[t])
    return walk.run()


def _checked_routes(world: GraphWorld, routes: Sequence[Sequence[int]]) -> tuple[tuple[int, ...], ...]:
    """The routes as tuples of ints; ValueError unless each is a non-empty walk
    over existing places joined by corridors."""
    routes = tuple(tuple(int(p) for p in r) for r in routes)
    if not routes or any(len(r) == 0 for r in routes):
        raise ValueError("need at least one route, each with at least one place")
    for t, r in enumerate(routes):
        for p in r:
            if not 0 <= p < len(world.places):
                raise ValueError(f"route {t}: place {p} does not exist")
        for k in range(len(r) - 1):
            world.corridor_between(r[k], r[k + 1])
    return routes


def _frames(routes: tuple[tuple[int, ...], ...], frames_deg: Sequence[float] | None,
            rng: np.random.Generator) -> list[float]:
    """Each trace's odometry frame against the world, degrees: the given ones,
    or the world frame for trace 0 and a random rotation for the others."""
    if frames_deg is None:
        return [0.0] + [float(rng.uniform(0.0, 360.0)) for _ in routes[1:]]
    if len(frames_deg) != len(routes):
        raise ValueError("frames_deg needs one frame per route")
    return [float(f) for f in frames_deg]


class _Walk:
    """The traces of :func:`simulate` walked visit by visit in one numbering.

    Holds the facts written so far, the truth of every visit, and for each
    trace its position on its route, its accumulated heading drift (degrees)
    and the travel it is on (source visit, source dstate, star index of the
    arrival dstate) until the next visit ends it. Every random draw comes from
    ``rng`` in visit order: a visit's heading noise, then, when it leaves, its
    travel's length noise and the drift that travel adds.
    """

    def __init__(self, world: GraphWorld, routes: tuple[tuple[int, ...], ...], frames: list[float],
                 rng: np.random.Generator, *, drift_deg_per_travel: float, length_noise: float,
                 heading_noise_deg: float) -> None:
        self.world, self.routes, self.frames, self.rng = world, routes, frames, rng
        self.drift_deg_per_travel = drift_deg_per_travel
        self.length_noise = length_noise
        self.heading_noise_deg = heading_noise_deg
        self.obs = Observations()
        self.place_of: list[int] = []
        self.offset_of: list[int] = []
        self.trace_of: list[int] = []
        self.position = [0] * len(routes)
        self.drift = [0.0] * len(routes)
        self.pending: list[tuple[int, int, int] | None] = [None] * len(routes)

    def visit(self, v: int, t: int, start_heading: float | None) -> None:
        """Visit ``v``, trace ``t``'s next place: arrive (or start), write the
        star's facts, and leave towards the route's next place if any."""
        route, k = self.routes[t], self.position[t]
        p = route[k]
        offset = self._start_offset(route, start_heading) if k == 0 else self._arrive(v, t)
        self.place_of.append(p)
        self.offset_of.append(offset)
        self.trace_of.append(t)
        self._write_star(v, t, p, offset)
        if k + 1 < len(route):
            self._leave(v, t, p, route[k + 1], offset)
        self.position[t] += 1

    def _start_offset(self, route: tuple[int, ...], aim: float | None) -> int:
        """Star index of dstate 0 of a trace's first visit: the dstate nearest
        to ``aim``, or by default to the direction of the first travel."""
        p = route[0]
        star = self.world.stars[p]
        if aim is None:
            aim = (_heading_towards(self.world, p, route[1]) if len(route) > 1 else star[0].heading)
        return min(range(len(star)), key=lambda i: (angle_diff(star[i].heading, aim), i))

    def _arrive(self, v: int, t: int) -> int:
        """End trace ``t``'s travel at visit ``v``; the arrival dstate's star index."""
        src_visit, src_dstate, arrival = self.pending[t]  # type: ignore[misc]
        self.obs.travels.append(Travel(src_visit, src_dstate, v, 0))
        return arrival

    def _write_star(self, v: int, t: int, p: int, offset: int) -> None:
        """The dstates, reverses and noisy headings of visit ``v`` at place ``p``."""
        star = self.world.stars[p]
        size = len(star)
        local = [star[(offset + i) % size] for i in range(size)]
        for i, d in enumerate(local):
            self.obs.dstates.append(Dstate(v, i, d.law))
        for i, d in enumerate(local):
            self.obs.reverses.append(Reverse(v, i, (d.reverse - offset) % size))
        headings = _noisy_headings(local, self.frames[t] + self.drift[t], self.heading_noise_deg, self.rng)
        for i, deg in enumerate(headings):
            self.obs.headings.append(Heading(v, i, deg))

    def _leave(self, v: int, t: int, p: int, q: int, offset: int) -> None:
        """Trace ``t`` leaves visit ``v`` at ``p`` for ``q``: the travel is
        pending, its noisy length written, its heading drift added."""
        world = self.world
        c = world.corridor_between(p, q)
        out = world.leave[(p, c)]
        _, arrival = world.step[(p, out)]
        self.pending[t] = (v, (out - offset) % len(world.stars[p]), arrival)
        u = float(self.rng.uniform(-self.length_noise, self.length_noise)) if self.length_noise > 0 else 0.0
        cm = max(1, int(round(world.corridors[c].length * 100.0 * (1.0 + u))))
        self.obs.lengths.append(TravelLength(v, cm))
        if self.drift_deg_per_travel > 0:
            self.drift[t] += float(self.rng.normal(0.0, self.drift_deg_per_travel))

    def run(self) -> Run:
        """The facts (travels in order) and truth of every visit so far."""
        self.obs.travels.sort()
        return Run(self.obs, tuple(self.place_of), tuple(self.offset_of), tuple(self.trace_of),
                   tuple(self.frames), self.routes)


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
        gaps = [math.degrees(wrap_2pi(local[i].heading - local[(i + 1) % size].heading)) for i in range(size)]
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
