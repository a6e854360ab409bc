"""Team exploration in the simulator: N robots, one shared abducer, targets by auction.

``python -m bridge explore --world W --robots N`` (issue 6, "A team of
robots"; paper 001, sec. 4). What happens:

- **Robots.** Each robot is a :class:`sim.robot.Robot` with its own seed, in
  its own pymunk space (robots do not bump into each other: a robot parked
  at a place centre would otherwise block the corridor for the others; the
  simulator can share a space, this driver does not use it). Start poses are
  true place centres of the world's ground truth (read for the start only,
  never for control): ``dispersed`` = N different places, spread by
  farthest-first over the true segments, or ``same`` = all at one place.
  Start headings are random.
- **Unrelated frames.** Every robot's odometry is started in a random frame
  of its own (random rotation and shift against the world), so the headings
  in its facts relate to no other robot's: the abducer must merge the traces
  without known relative poses (SPEC section 1: a trace starts where no
  travel arrives; A7 compares headings only within a trace).
- **Simulated time.** The robots move concurrently in simulated time by a
  discrete-event scheme: when a robot departs, its travel is simulated at
  once (the spaces are independent) and its arrival is queued at its own
  clock; arrivals are then taken in time order, so visits are numbered in
  the order they happen and the travels are ``travel/4`` facts
  (``Travel(src, dstate, to_visit, arrival)``; ``travel/3`` when the two
  visits happen to be consecutive). A robot that wins no target waits
  (its clock advances to the next event).
- **Shared map and market.** One :class:`bridge.abducer.IncrementalAbducer`
  takes every visit (through :func:`bridge.online.add_visit_online`, which
  splits a trace when no map explains a visit: a kidnapping). After each
  visit, the targets are the unexplored travelable place dstates of the
  current preferred map (:func:`bridge.explore.unexplored`) not already
  claimed by a robot on its way; every idle robot bids its travel cost
  through the map (shortest path, each segment weighted by the mean
  odometric length of the travels the map puts on it) and
  :func:`bridge.market.sequential_auction` gives each robot at most one
  target, lowest bid first. A winner takes the first step of its way and
  bids again on arrival (the map may have changed meanwhile). A target is
  claimed as (visit, dstate of that visit), which the next map translates
  through ``place_of``/``rotation``, because place names change when maps
  are revised. The run stops when the preferred map has no unexplored
  dstate.
- **Appearance** (optional, ``--appearance soft|hard``): one panoramic camera
  renders at every arrival's true pose and the abducer gets ``looks_same`` /
  ``looks_different`` facts (extension A9) between visits of any robots.
  Without them, traces in unrelated frames on a symmetric floor merge in as
  many ways as the floor has symmetries (the map has the true sizes, the
  visits are grouped wrongly); soft mode picks among equally simple maps,
  hard mode also rules out folds with fewer places.
- **Kidnapping** (optional, once): a chosen robot, on the first arrival
  after a given number of its travels along a segment the map already
  knows, is moved without notice to another true place; the driver's trace
  split must catch it and the later map must merge the new trace back.
- **Metrics**: simulated time (and travels) until every true segment has
  been travelled, and the paper's repeat coverage rate
  (:func:`bridge.market.repeat_coverage_rate`) over places (visits against
  true places) and over segments (travels against true segments); whether
  the final map is the true one (sizes and the visit partition against the
  true places) and unique.

Ground truth is read for the start poses, the kidnap destination, and
scoring only; the facts come from perception alone.
"""
from __future__ import annotations

import argparse
import heapq
import math
import os
import sys
import time as wallclock
from dataclasses import dataclass, field
from typing import TextIO

import numpy as np

from bridge.abducer import IncrementalAbducer, Result, TopoMap
from bridge.explore import (Eyes, ExploreError, SimRobotAgent, VisitRecord, appearance_consts,
                            arrival_dstate, star_facts, unexplored)
from bridge.market import Target, graph_from_edges, path_to, repeat_coverage_rate, \
    sequential_auction, shortest_paths
from bridge.online import add_visit_online
from bridge.schema import TRAVEL_LAWS, Observations, Travel, TravelLength

#: Start modes: robots at N different true places, or all at one.
START_MODES = ("dispersed", "same")
#: Metres: the half-width of the random shift of each robot's odometry frame.
FRAME_SHIFT_M = 50.0
#: Scale of the random turn of each robot's odometry frame (1: any angle).
FRAME_TURN = 1.0
#: Metres: the segment weight in bids before any travel was measured.
DEFAULT_SEGMENT_M = 10.0
#: Metres of true motion after which a departure's true heading is read (scoring).
HEADING_BASE_M = 1.0
STOP_DONE = "the preferred map has no travelable dstate without a segment"


class TeamError(ValueError):
    """A team run that cannot start (bad robot count, start mode, world)."""


# ------------------------------------------------------------------ robots
class TeamAgent(SimRobotAgent):
    """:class:`SimRobotAgent` started at a given true pose, with its odometry in
    a frame of its own: the world frame turned by ``frame[2]`` and shifted by
    ``frame[:2]``. Control needs only the robot's own frame, so nothing else
    changes; the facts' headings are then unrelated to any other robot's."""

    def __init__(self, world, pose: tuple[float, float, float], seed: int,
                 frame: tuple[float, float, float]) -> None:
        from sim.geometry import Pose
        from sim.robot import Robot
        self.robot = Robot(world, pose=Pose(*pose), seed=seed)
        tx, ty, phi = frame
        c, s = math.cos(phi), math.sin(phi)
        x, y, th = pose
        start = Pose(c * x - s * y + tx, s * x + c * y + ty,
                     (th + phi + math.pi) % (2 * math.pi) - math.pi)
        self.robot.odometry.pose = start
        self.robot.odom_trajectory[0] = start
        self.buffer = []
        self.core = None
        self.star = None

    def relocate(self, pose: tuple[float, float, float]) -> None:
        """Kidnap: move the robot to a true pose without telling it, and forget
        the approach scans (what it reads next is the new place)."""
        from sim.geometry import Pose
        self.robot.kidnap(Pose(*pose))
        self.buffer = []
        self.core = None
        self.star = None


@dataclass
class Arrival:
    """A simulated arrival waiting to become a visit (at the robot's clock)."""

    time: float
    robot: int
    star: object
    travel: tuple[int, int, float] | None          # (from visit, its dstate, length m)
    heading: float | None                          # arrival heading (odometry frame)
    true_pose: tuple[float, float, float]
    trajectory_index: int
    scans: list
    true_segment: tuple[int, int] | None = None    # the true (place, dstate) travelled
    kidnapped_to: int | None = None                # true place it was moved to


@dataclass
class TeamMember:
    """One robot's state in the team."""

    index: int
    agent: TeamAgent
    seed: int
    start_place: int
    frame: tuple[float, float, float]
    visit: int | None = None                       # its last visit (where it stands)
    busy: bool = False                             # travelling (arrival queued)
    claim: tuple[int, int] | None = None           # target as (visit, dstate of that visit)
    waited: float = 0.0                            # simulated seconds spent waiting
    travels: int = 0
    lost: str = ""                                 # why it dropped out, if it did
    star: object = None                            # the star of its last visit (its numbering)
    visits: list[int] = field(default_factory=list)

    @property
    def clock(self) -> float:
        """Simulated seconds: its robot's time plus its waiting."""
        return self.agent.robot.time + self.waited


@dataclass
class TeamRun:
    """The outcome of :func:`explore_team`."""

    obs: Observations = field(default_factory=Observations)
    visits: list[VisitRecord] = field(default_factory=list)
    robot_of: list[int] = field(default_factory=list)       # visit -> robot
    time_of: list[float] = field(default_factory=list)      # visit -> simulated time
    true_place_of: list[int | None] = field(default_factory=list)
    results: list[Result] = field(default_factory=list)
    members: list[TeamMember] = field(default_factory=list)
    cuts: list[int] = field(default_factory=list)           # visits where a trace was split
    kidnap_visit: int | None = None                          # visit made right after the kidnap
    stopped: str = ""
    end_time: float = 0.0
    cover_time: float | None = None                          # all true segments travelled
    cover_travels: int | None = None
    covered: set[tuple[int, int, int, int]] = field(default_factory=set)
    auctions: int = 0
    appearance_scores: dict[tuple[int, int], float] = field(default_factory=dict)  # (u, v) -> match

    @property
    def result(self) -> Result | None:
        return self.results[-1] if self.results else None

    def true_places(self) -> list[int]:
        """Visit -> its true place (scoring); a visit at no true place gets a
        place of its own, ``-1 - visit``, so it equals no other visit's."""
        return [p if p is not None else -1 - v for v, p in enumerate(self.true_place_of)]


# ------------------------------------------------------------ start poses
def _truth_graph(truth) -> dict:
    """True places joined by true segments, weighted by straight-line distance."""
    return graph_from_edges(
        (a, b, math.hypot(truth.places[a].x - truth.places[b].x, truth.places[a].y - truth.places[b].y))
        for a, _, b, _ in truth.segments)


def start_places(world, robots: int, mode: str, rng: np.random.Generator) -> list[int]:
    """True start places: ``same`` = one random place for all; ``dispersed`` = a
    random first place, then again and again the place farthest (through the
    true segments) from those chosen."""
    truth = world.truth
    if truth is None or not truth.places:
        raise TeamError(f"world {world.name!r} has no ground truth: team starts are true places")
    n = len(truth.places)
    if mode not in START_MODES:
        raise TeamError(f"start mode must be one of {', '.join(START_MODES)}, got {mode!r}")
    if robots < 1:
        raise TeamError(f"--robots must be at least 1, got {robots}")
    first = int(rng.integers(n))
    if mode == "same":
        return [first] * robots
    if robots > n:
        raise TeamError(f"dispersed start: {robots} robots but the world has only {n} places")
    graph = _truth_graph(truth)
    chosen = [first]
    nearest = dict(shortest_paths(graph, first)[0])
    while len(chosen) < robots:
        rest = [p for p in range(n) if p not in chosen]
        far = max(rest, key=lambda p: (nearest.get(p, math.inf), -p))
        chosen.append(far)
        for p, d in shortest_paths(graph, far)[0].items():
            nearest[p] = min(nearest.get(p, math.inf), d)
    return chosen


# ------------------------------------------------------------ map helpers
def place_node(topo: TopoMap, visit: int, dstate: int) -> tuple[int, int]:
    """The place dstate that dstate ``dstate`` of ``visit`` is in map ``topo``."""
    p = topo.place_of[visit]
    return p, (dstate + topo.rotation[visit]) % len(topo.stars[p])


def visit_dstate(topo: TopoMap, visit: int, place_dstate: int) -> int:
    """The dstate of ``visit`` that is dstate ``place_dstate`` of its place."""
    k = len(topo.stars[topo.place_of[visit]])
    return (place_dstate - topo.rotation[visit]) % k


def map_graph(topo: TopoMap, obs: Observations) -> dict[int, dict[int, float]]:
    """The map's places joined by its segments, each weighted by the mean
    odometric length (m) of the travels the map puts between its two places
    (the mean of all travels, or DEFAULT_SEGMENT_M, when none)."""
    length = {x.visit: x.cm / 100.0 for x in obs.lengths}
    between: dict[frozenset[int], list[float]] = {}
    for t in obs.travels:
        if t.visit in length and t.visit in topo.place_of and t.to_visit in topo.place_of:
            key = frozenset((topo.place_of[t.visit], topo.place_of[t.to_visit]))
            between.setdefault(key, []).append(length[t.visit])
    everything = [m for ms in between.values() for m in ms]
    default = sum(everything) / len(everything) if everything else DEFAULT_SEGMENT_M
    graph: dict[int, dict[int, float]] = {p: {} for p in topo.places}
    for s in topo.segments:
        ms = between.get(frozenset((s.place, s.to_place)))
        w = sum(ms) / len(ms) if ms else default
        graph[s.place][s.to_place] = min(w, graph[s.place].get(s.to_place, math.inf))
    return graph


def first_step(topo: TopoMap, graph: dict, here: int, target: tuple[int, int]) -> int:
    """The place dstate of ``here`` to leave along towards ``target`` (place, dstate):
    the target dstate itself when ``here`` is its place, else the segment to the
    next place of the shortest way (the lowest dstate among parallel ones)."""
    place, dstate = target
    if place == here:
        return dstate
    _, prev = shortest_paths(graph, here)
    way = path_to(prev, here, place)
    nxt = way[1]
    return min(s.dstate for s in topo.segments if s.place == here and s.to_place == nxt)


def trace_starts(obs: Observations) -> dict[int, int]:
    """Visit -> the first visit of its trace (travels as kept: cut ones dropped)."""
    return obs.trace_starts()


Check = tuple[int, tuple[tuple[int, int], ...], frozenset[int]]


def verification_targets(topo: TopoMap, obs: Observations, members: list[TeamMember]) -> list[Check]:
    """Segments of the map travelled (either way) by robots of fewer than two
    traces, while a robot of another trace is still going: (segment number,
    its two departure nodes, the traces that travelled it)."""
    trace = trace_starts(obs)
    active = {trace[m.visit] for m in members if not m.lost and m.visit is not None}
    segs = topo.undirected_segments()
    node_seg: dict[tuple[int, int], int] = {}
    ends: list[tuple[tuple[int, int], ...]] = []
    for k, s in enumerate(segs):
        back = (s.to_place, topo.reverses[(s.to_place, s.to_dstate)])
        node_seg[(s.place, s.dstate)] = node_seg[back] = k
        ends.append(((s.place, s.dstate), back))
    seen: list[set[int]] = [set() for _ in segs]
    for t in obs.travels:
        k = node_seg.get(place_node(topo, t.visit, t.dstate))
        if k is not None:
            seen[k].add(trace[t.visit])
    return [(k, ends[k], frozenset(seen[k])) for k in range(len(segs))
            if len(seen[k]) < 2 and active - seen[k]]


def eligible_auction(graph: dict, robots: dict[int, tuple[int, int]],
                     checks: list[Check]) -> list[tuple[int, tuple[int, int]]]:
    """Sequential single-item auction of verification targets: robot -> (place,
    trace); a robot bids only on segments its trace has not travelled, its cost
    the way (m) to the nearer end; lowest bid first, ties to the lower robot,
    then the lower segment. Returns (robot, departure node) awards."""
    table = []
    for r, (place, tr) in robots.items():
        dist, _ = shortest_paths(graph, place)
        for k, ends, seen in checks:
            if tr in seen:
                continue
            options = [(dist[e[0]], e) for e in ends if e[0] in dist]
            if options:
                cost, end = min(options)
                table.append((round(cost, 9), r, k, end))
    table.sort()
    awards, done_r, done_k = [], set(), set()
    for _, r, k, end in table:
        if r not in done_r and k not in done_k:
            awards.append((r, end))
            done_r.add(r)
            done_k.add(k)
    return awards


def _known_segment(topo: TopoMap, place: int, dstate: int) -> bool:
    return any(s.place == place and s.dstate == dstate for s in topo.segments)


# ------------------------------------------------------------- truth side
def _true_departure(world, agent: TeamAgent, start_index: int) -> tuple[int, int] | None:
    """The true (place, dstate) a travel left by: the true place where it began and
    the direction of the first HEADING_BASE_M metres of true motion (scoring only)."""
    truth = world.truth
    traj = agent.robot.trajectory
    x0, y0, _ = traj[start_index]
    place = truth.place_at(x0, y0, radius=2.0)
    if place is None:
        return None
    for pose in traj[start_index:]:
        if math.hypot(pose.x - x0, pose.y - y0) >= HEADING_BASE_M:
            return place, truth.dstate_at(place, math.atan2(pose.y - y0, pose.x - x0))
    return None


def _segment_lookup(truth) -> dict[tuple[int, int], tuple[int, int, int, int]]:
    """(place, dstate) leaving along either direction of a true segment -> the segment."""
    out = {}
    for seg in truth.segments:
        a, da, b, db = seg
        out[(a, da)] = seg
        out[(b, truth.places[b].star[db].reverse)] = seg
    return out


def _kidnap_destination(world, here: int, rng: np.random.Generator) -> tuple[int, tuple[float, float, float]]:
    """Another true place (preferably one whose star differs in size from the
    place the robot truly reached) and a pose there facing along a dstate the
    robot could have arrived on."""
    truth = world.truth
    k_here = len(truth.places[here].star)
    others = [p.id for p in truth.places if p.id != here]
    differ = [p for p in others if len(truth.places[p].star) != k_here]
    pool = differ or others
    dest = pool[int(rng.integers(len(pool)))]
    place = truth.places[dest]
    ok = [d for d in place.star if place.star[d.reverse].law in TRAVEL_LAWS]
    heading = (ok or list(place.star))[0].heading
    return dest, (place.x, place.y, heading)


# ------------------------------------------------------------------ driver
def explore_team(world, robots: int = 2, *, seed: int = 0, start: str = "dispersed",
                 max_travels: int = 80, kidnap: tuple[int, int] | None = None,
                 verify: bool = True, cap: int = 100_000, appearance: str = "off",
                 out: TextIO | None = sys.stdout) -> TeamRun:
    """Explore ``world`` with ``robots`` robots sharing one abducer (see the module
    docstring). ``kidnap=(robot, n)``: that robot is moved without notice once, on
    its first arrival after at least ``n`` of its travels along a known segment.
    ``max_travels`` bounds the travels of the whole team.

    ``verify``: when the map has no unexplored dstate, go on until every
    segment of the map has been travelled by robots of two different traces
    (or no robot of another trace is left): fewest places merges traces in
    unrelated frames wherever their stars allow, and only a robot travelling
    a segment another trace observed can refute a wrong merge (A7 compares
    headings within its own trace). Without it the run stops at the first
    complete map, as the single-robot explorer does.

    ``appearance``: "off", or "hard" / "soft": one panoramic camera renders at
    every arrival's true pose and the abducer gets looks_same /
    looks_different facts (A9) between visits of every robot; this is what
    can tell apart the merges that a symmetric floor allows between robots
    whose frames are unrelated."""
    consts = appearance_consts(appearance)
    eyes = Eyes(world, seed) if consts else None
    rng = np.random.default_rng(np.random.SeedSequence([seed, robots, START_MODES.index(start)
                                                        if start in START_MODES else 9]))
    places = start_places(world, robots, start, rng)
    if kidnap is not None and not 0 <= kidnap[0] < robots:
        raise TeamError(f"kidnap robot {kidnap[0]} does not exist (robots 0..{robots - 1})")
    truth = world.truth
    seg_of = _segment_lookup(truth)
    run = TeamRun()
    if eyes is not None:
        run.appearance_scores = eyes.tracker.scores
    queue: list[tuple[float, int, int, Arrival]] = []
    order = 0
    for r, p in enumerate(places):
        tp = truth.places[p]
        heading = float(rng.uniform(-math.pi, math.pi))
        frame = (float(rng.uniform(-FRAME_SHIFT_M, FRAME_SHIFT_M)),
                 float(rng.uniform(-FRAME_SHIFT_M, FRAME_SHIFT_M)),
                 float(rng.uniform(-math.pi, math.pi)) * FRAME_TURN)
        robot_seed = int(rng.integers(2 ** 31))
        agent = TeamAgent(world, (tp.x, tp.y, heading), robot_seed, frame)
        member = TeamMember(r, agent, robot_seed, p, frame)
        run.members.append(member)
        try:
            star = agent.perceive(None)
        except ExploreError as exc:
            member.lost = f"at its start: {exc}"
            continue
        pose = agent.robot.pose
        arrival = Arrival(0.0, r, star, None, None, (pose.x, pose.y, pose.theta),
                          len(agent.robot.trajectory) - 1, list(agent.buffer))
        member.busy = True
        heapq.heappush(queue, (0.0, order, r, arrival))
        order += 1
    abducer = IncrementalAbducer(consts)
    kidnap_pending = kidnap is not None
    v = 0
    total_travels = 0
    while queue:
        now, _, r, arrival = heapq.heappop(queue)
        member = run.members[r]
        member.busy = False
        star = arrival.star
        facts = star_facts(v, star)
        if arrival.travel is not None:
            src, dst_i, length = arrival.travel
            j = arrival_dstate(star, arrival.heading)  # type: ignore[arg-type]
            facts.travels.append(Travel(src, dst_i, v, j))
            facts.lengths.append(TravelLength(src, max(1, int(round(length * 100)))))
        if eyes is not None:
            eyes.look(v, len(star.dstates), arrival.true_pose, facts)
        run.visits.append(VisitRecord(v, star, star.center, arrival.true_pose[:2],
                                      arrival.trajectory_index, arrival.scans))
        run.robot_of.append(r)
        run.time_of.append(now)
        run.true_place_of.append(truth.place_at(*arrival.true_pose[:2], radius=2.0))
        if arrival.kidnapped_to is not None:
            run.kidnap_visit = v
        if arrival.true_segment is not None and arrival.true_segment in seg_of:
            run.covered.add(seg_of[arrival.true_segment])
            if run.cover_time is None and len(run.covered) == len(truth.segments):
                run.cover_time, run.cover_travels = now, total_travels
        result, facts, split = add_visit_online(abducer, facts, count=False, cap=cap, out=None,
                                                so_far=run.obs)
        if split:
            run.cuts.append(v)
        if out:
            _progress(out, v, r, now, result, split)
        run.obs.extend(facts)
        run.results.append(result)
        member.visit = v
        member.star = star
        member.visits.append(v)
        member.claim = None
        run.end_time = now
        v += 1
        topo = result.map
        if topo is None:
            run.stopped = f"no map explains visit {v - 1}"
            break
        todo = unexplored(topo)
        checks = verification_targets(topo, run.obs, run.members) if verify and not todo else []
        if not todo and not checks:
            if queue and queue[0][0] <= now and queue[0][3].travel is None:
                continue   # robots still to make their start visit at this moment
            run.stopped = STOP_DONE + (" and every segment was travelled by two traces"
                                       if verify and len(run.members) > 1 else "")
            break
        if total_travels >= max_travels:
            run.stopped = f"stopped after {max_travels} travels"
            break
        # ---- the market: idle robots bid for the free targets
        idle = [m for m in run.members if not m.busy and not m.lost and m.visit is not None]
        claimed = {place_node(topo, *m.claim) for m in run.members if m.busy and m.claim}
        graph = map_graph(topo, run.obs)
        if todo:
            targets = [Target((p, d), ((p, 0.0),)) for p, d in todo if (p, d) not in claimed]
            awards = [(a.robot, a.target) for a in
                      sequential_auction(graph, {m.index: topo.place_of[m.visit] for m in idle}, targets)] \
                if targets and idle else []
        else:
            trace = trace_starts(run.obs)
            awards = eligible_auction(graph, {m.index: (topo.place_of[m.visit], trace[m.visit]) for m in idle},
                                      [c for c in checks if not claimed & set(c[1])])
        if awards:
            run.auctions += 1
        for robot, target in awards:
            if total_travels >= max_travels:
                break
            m = run.members[robot]
            here = topo.place_of[m.visit]
            place_d = first_step(topo, graph, here, target)
            if m.clock < now:
                m.waited += now - m.clock
            do_kidnap = (kidnap_pending and m.index == kidnap[0] and m.travels >= kidnap[1]
                         and _known_segment(topo, here, place_d))
            arrival = _depart(world, m, topo, place_d, target, do_kidnap, rng)
            total_travels += 1
            if arrival is None:
                continue
            if arrival.kidnapped_to is not None:
                kidnap_pending = False
            heapq.heappush(queue, (arrival.time, order, m.index, arrival))
            order += 1
        if not queue:
            # Nobody travels and nobody won anything: the remaining targets are
            # out of every idle robot's reach through the map.
            run.stopped = "no robot can reach an unexplored dstate through the map"
            break
    else:
        if not run.stopped:
            run.stopped = "every robot dropped out"
    return run


def _progress(out: TextIO, v: int, robot: int, now: float, result: Result, split: bool) -> None:
    """One line per visit: who made it, when, and the preferred map's size."""
    if split:
        print(f"visit {v}: no map explains it; splitting the trace here "
              f"(robot {robot} was moved without notice)", file=out)
    topo = result.map
    head = f"visit {v:3d} (robot {robot}, {now:6.1f} s): "
    if topo is None:
        print(head + "no map explains the observations", file=out, flush=True)
        return
    print(head + f"{topo.num_places} places, {topo.num_paths} paths, {topo.num_segments} segments, "
          f"{len(unexplored(topo))} unexplored" + ("" if result.unique else " (preferred map not unique)"),
          file=out, flush=True)


def _depart(world, m: TeamMember, topo: TopoMap, place_d: int, target: tuple[int, int],
            do_kidnap: bool, rng: np.random.Generator) -> Arrival | None:
    """Send robot ``m`` along place dstate ``place_d`` of its place; simulate the
    whole travel now and return its arrival (None if the robot dropped out)."""
    agent = m.agent
    v = m.visit
    i = visit_dstate(topo, v, place_d)
    d = m.star.dstates[i]
    start_index = len(agent.robot.trajectory) - 1
    m.travels += 1
    m.claim = (target[0], target[1])
    try:
        length, heading = agent.depart(m.star, d)
    except ExploreError as exc:
        m.lost = f"after visit {v}: {exc}"
        m.claim = None
        return None
    true_seg = _true_departure(world, agent, start_index)
    kidnapped_to = None
    if do_kidnap:
        here = world.truth.place_at(agent.robot.pose.x, agent.robot.pose.y, radius=2.0)
        dest, pose = _kidnap_destination(world, here if here is not None else -1, rng)
        agent.relocate(pose)
        kidnapped_to = dest
    try:
        arrived = agent.perceive(heading)
    except ExploreError as exc:
        m.lost = f"after visit {v}: {exc}"
        m.claim = None
        return None
    pose = agent.robot.pose
    m.busy = True
    return Arrival(m.clock, m.index, arrived, (v, i, length), heading, (pose.x, pose.y, pose.theta),
                   len(agent.robot.trajectory) - 1, list(agent.buffer), true_seg, kidnapped_to)


# ---------------------------------------------------------------- scoring
@dataclass
class TeamScore:
    """How a team run did against the ground truth (scoring only)."""

    robots: int
    start: str
    places: int
    paths: int
    segments: int
    truth: tuple[int, int, int]
    sizes_true: bool          # places, paths, segments equal the truth's
    partition_true: bool      # every map place is exactly the visits at one true place
    unique: bool
    visits: int
    travels: int
    cover_time: float | None
    cover_travels: int | None
    end_time: float
    node_repeat: float        # paper's repeat coverage rate over places, percent
    segment_repeat: float     # the same formula over segments (travels), percent
    cuts: int
    stopped: str


def partition_is_true(topo: TopoMap, true_place_of: list[int | None]) -> bool:
    """Every visit's map place is the place of the first visit at its true place."""
    if None in true_place_of:
        return False
    first: dict[int, int] = {}
    for v, p in enumerate(true_place_of):
        first.setdefault(p, v)  # type: ignore[arg-type]
    return all(topo.place_of.get(v) == first[p] for v, p in enumerate(true_place_of))  # type: ignore[index]


def score(world, run: TeamRun, start: str) -> TeamScore:
    """Score ``run`` against ``world.truth``."""
    truth = world.truth
    result = run.result
    topo = result.map if result is not None else None
    t = (len(truth.places), truth.num_paths(), truth.num_segments())
    sizes = (topo.num_places, topo.num_paths, topo.num_segments) if topo else (0, 0, 0)
    travels = len(run.obs.travels) + len(run.cuts)
    return TeamScore(
        robots=len(run.members), start=start, places=sizes[0], paths=sizes[1], segments=sizes[2],
        truth=t, sizes_true=sizes == t,
        partition_true=bool(topo) and partition_is_true(topo, run.true_place_of),
        unique=bool(result and result.unique), visits=len(run.visits), travels=travels,
        cover_time=run.cover_time, cover_travels=run.cover_travels, end_time=run.end_time,
        node_repeat=repeat_coverage_rate(len(run.visits), len(truth.places)),
        segment_repeat=repeat_coverage_rate(travels, len(truth.segments)) if truth.segments else 0.0,
        cuts=len(run.cuts), stopped=run.stopped)


def appearance_report(run: TeamRun) -> str:
    """How many looks_same / looks_different facts of the run are right (scoring)."""
    from bridge.appearance import fact_accuracy
    a = fact_accuracy(run.obs, run.true_places())
    return (f"looks_same {a['same_right']} right, {a['same_wrong']} wrong; "
            f"looks_different {a['different_right']} right, {a['different_wrong']} wrong")


# --------------------------------------------------------------- pictures
def draw_trajectories(world, run: TeamRun, path: str, title: str = "") -> str:
    """PNG of the world's walls and every robot's true trajectory (one colour
    each), start places as circles, kidnaps as dashed jumps with a cross."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import LineCollection
    xmin, ymin, xmax, ymax = world.bounds
    w, h = max(xmax - xmin, 1.0), max(ymax - ymin, 1.0)
    fig, ax = plt.subplots(figsize=(8, 8 * h / w + 0.5) if w >= h else (8 * w / h + 0.5, 8), dpi=100)
    ax.add_collection(LineCollection(world.walls.reshape(-1, 2, 2), colors="k", linewidths=0.8))
    colours = plt.get_cmap("tab10")
    for m in run.members:
        c = colours(m.index % 10)
        traj = m.agent.robot.trajectory
        cuts = sorted(set(m.agent.robot.kidnaps))
        pieces, last = [], 0
        for k in cuts:
            pieces.append(traj[last:k])
            ax.plot([traj[k - 1].x, traj[k].x], [traj[k - 1].y, traj[k].y], "--", color=c, lw=0.8)
            ax.plot(traj[k].x, traj[k].y, "x", color=c, ms=10, mew=2)
            last = k
        pieces.append(traj[last:])
        for i, piece in enumerate(pieces):
            if len(piece):
                xy = np.array([(p.x, p.y) for p in piece])
                ax.plot(xy[:, 0], xy[:, 1], "-", color=c, lw=1.3, alpha=0.8,
                        label=f"robot {m.index} ({m.travels} travels)" if i == 0 else None)
        ax.plot(traj[0].x, traj[0].y, "o", color=c, ms=9, mec="k")
    if world.truth is not None:
        for p in world.truth.places:
            ax.annotate(str(p.id), (p.x, p.y), textcoords="offset points", xytext=(4, 4), fontsize=7,
                        color="tab:gray")
    ax.legend(loc="upper right", fontsize=8)
    ax.set_xlim(xmin - 1, xmax + 1)
    ax.set_ylim(ymin - 1, ymax + 1)
    ax.set_aspect("equal")
    ax.set_title(title or f"{world.name}: true trajectories of {len(run.members)} robots")
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path


# -------------------------------------------------------------------- CLI
def _parse_kidnap(text: str | None) -> tuple[int, int] | None:
    """``ROBOT:TRAVELS`` (e.g. ``1:2``) or None."""
    if text in (None, ""):
        return None
    try:
        a, b = str(text).split(":")
        return int(a), int(b)
    except ValueError:
        raise TeamError(f"--kidnap wants ROBOT:TRAVELS (e.g. 1:2), got {text!r}") from None


def run_team(args: argparse.Namespace) -> int:
    """``python -m bridge explore --robots N`` (N > 1, or any N routed here):
    explore with a team, write facts.lp, map.json, map.png and trajectories.png
    to ``args.out``. Reads ``args.world, .out, .robots, .seed, .max_travels,
    .count_cap, .mode`` and, when present, ``args.start`` (dispersed|same) and
    ``args.kidnap`` (ROBOT:TRAVELS) and ``args.appearance`` (off|hard|soft). Exit 0 with a map, 1 without, 2 on an
    input error."""
    from bridge.explore_cli import load_world, truth_counts
    from bridge.layout import relax
    from bridge.pictures import draw_map
    from bridge.report import map_json, summary_line, write_map_json
    if getattr(args, "mode", "lpm") != "lpm":
        print("input error: team exploration runs in --mode lpm only", file=sys.stderr)
        return 2
    try:
        world = load_world(args.world)
        start = getattr(args, "start", None) or "dispersed"
        kidnap = _parse_kidnap(getattr(args, "kidnap", None))
        if world.truth is None:
            raise TeamError(f"world {args.world!r} has no ground truth: team starts are true places")
        begun = wallclock.perf_counter()
        print(f"exploring {args.world} with {args.robots} robots ({start} start, seed {args.seed}); "
              "one line per visit:")
        appearance = getattr(args, "appearance", None) or "off"
        run = explore_team(world, args.robots, seed=args.seed, start=start,
                           max_travels=args.max_travels, kidnap=kidnap, cap=args.count_cap,
                           appearance=appearance)
    except (TeamError, ValueError) as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    print(f"stopped: {run.stopped} ({wallclock.perf_counter() - begun:.1f} s)")
    result = run.result
    if result is None or result.map is None:
        print("no map: nothing to write", file=sys.stderr)
        return 1
    abducer = IncrementalAbducer(appearance_consts(appearance))
    for w in run.obs.visits():
        abducer.add_visit(run.obs.for_visit(w), solve=False)
    result = abducer.preferred()
    result.candidates, result.capped = abducer.count(args.count_cap)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "facts.lp"), "w", encoding="utf-8") as handle:
        handle.write(run.obs.to_text())
    data = map_json(result, visits=len(run.obs.visits()), travels=len(run.obs.travels),
                    truth=truth_counts(world))
    write_map_json(os.path.join(args.out, "map.json"), data)
    draw_map(result.map, relax(result.map, run.obs), os.path.join(args.out, "map.png"),
             title=f"{args.world}, {args.robots} robots: preferred map, relaxed layout")
    draw_trajectories(world, run, os.path.join(args.out, "trajectories.png"))
    s = score(world, run, start)
    for m in run.members:
        print(f"robot {m.index}: start at true place {m.start_place}, {m.travels} travels, "
              f"visits {m.visits[:12]}{'...' if len(m.visits) > 12 else ''}"
              + (f"; dropped out {m.lost}" if m.lost else ""))
    if run.cuts:
        print(f"trace split at visit(s) {run.cuts}" + (f" (kidnap arrival: visit {run.kidnap_visit})"
                                                        if run.kidnap_visit is not None else ""))
    cover = "never" if s.cover_time is None else f"{s.cover_time:.1f} s ({s.cover_travels} travels)"
    print(f"every true segment travelled: {cover}; end {s.end_time:.1f} s; "
          f"repeat coverage rate {s.node_repeat:.0f} % (places), {s.segment_repeat:.0f} % (segments)")
    t = data["truth"]
    verdict = " = the true map" if s.sizes_true and s.partition_true else \
        f" (truth: {t['num_places']} places, {t['num_paths']} paths, {t['num_segments']} segments" \
        + ("; sizes agree but visits are grouped wrongly" if s.sizes_true else "") + ")"
    print(summary_line(data, verdict))
    if run.obs.looks_same or run.obs.looks_different:
        print("appearance facts against the truth: " + appearance_report(run))
    print(f"wrote {args.out}/: facts.lp map.json map.png trajectories.png")
    return 0


def main(argv: list[str] | None = None) -> int:
    """``python -m bridge.team --world W --robots N --out DIR [--start same] [--kidnap R:T]``:
    the team run alone (the same as ``python -m bridge explore`` with N > 1)."""
    p = argparse.ArgumentParser(prog="python -m bridge.team", description=main.__doc__)
    p.add_argument("--world", required=True)
    p.add_argument("--out", required=True)
    p.add_argument("--robots", type=int, default=2)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-travels", type=int, default=80)
    p.add_argument("--count-cap", type=int, default=100_000)
    p.add_argument("--mode", choices=["lpm", "views"], default="lpm")
    p.add_argument("--start", choices=list(START_MODES), default="dispersed")
    p.add_argument("--kidnap", default=None, help="ROBOT:TRAVELS, e.g. 1:2")
    p.add_argument("--appearance", choices=["off", "hard", "soft"], default="off")
    return run_team(p.parse_args(argv))


if __name__ == "__main__":
    raise SystemExit(main())
