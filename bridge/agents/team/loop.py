"""The team's event loop: arrivals become visits of one shared abducer, and
after each visit the idle robots bid for the free targets of the current map.

Robots move concurrently in simulated time by a discrete-event scheme: when
a robot departs, its travel is simulated at once (the robots' spaces are
independent) and its arrival is queued at its own clock; arrivals are taken
in time order, so visits are numbered in the order they happen. See
:mod:`bridge.agents.team` for the whole design.
"""
from __future__ import annotations

import heapq
import math
import sys
from typing import Callable, Sequence, TextIO

import numpy as np

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.online import add_visit_online, interruption
from bridge.abduce.progress import step_line
from bridge.abduce.topomap import Result, TopoMap
from bridge.agents import donechecks, solvelimit
from bridge.agents.auction import Target, sequential_auction
from bridge.agents.disambiguate import (
    MAX_DISAMBIGUATING_TRAVELS,
    STOP_AMBIGUOUS,
    STOP_AMBIGUOUS_BUDGET,
    ambiguity_departure,
    not_unique_reason,
)
from bridge.agents.explore import VisitRecord
from bridge.agents.eyes import Eyes, appearance_consts
from bridge.agents.navigation import (
    STOP_DONE,
    first_step,
    known_segment,
    map_graph,
    no_departure_reason,
    unexplored,
)
from bridge.agents.robot import ExploreError, arriving_travel
from bridge.agents.team.members import (
    FRAME_SHIFT_M,
    FRAME_TURN,
    START_MODES,
    STOP_NO_ROBOT,
    Arrival,
    TeamAgent,
    TeamError,
    TeamMember,
    TeamRun,
    start_places,
)
from bridge.agents.team.scoring import kidnap_destination, segment_lookup, true_departure
from bridge.agents.team.verification import (
    Check,
    eligible_auction,
    team_budget,
    team_budget_reason,
    verification_targets,
)
from bridge.facts.schema import Observations
from bridge.facts.visit import visit_facts
from bridge.report.truth import VISIT_RADIUS_M
from sim.noise import SimNoise


def done_reason(result: Result, verified: bool, telling: int, visits: Sequence = (),
                obs: Observations | None = None) -> str:
    """Why a team run with nothing left to travel ends: STOP_DONE (and every
    segment travelled by two traces, when ``verified``), or the fragments no
    control law follows that it leaves (navigation.no_departure_reason), or
    why the checks before done doubt the map (:func:`bridge.agents.donechecks.doubt`
    on the run's ``visits`` and facts ``obs``, odometry compared within each
    trace: each robot has a frame of its own); when the preferred map is not
    unique, that first (the disambiguating travels spent, or none that tells
    the maps apart), never "done"."""
    frames = obs.trace_starts() if obs is not None else {}
    reason = donechecks.checked(no_departure_reason(result.map), result.map, visits, obs, frame_of=frames)
    if not result.unique:
        return not_unique_reason(reason, STOP_AMBIGUOUS_BUDGET.format(n=MAX_DISAMBIGUATING_TRAVELS)
                                 if telling >= MAX_DISAMBIGUATING_TRAVELS else STOP_AMBIGUOUS)
    if reason != STOP_DONE:
        return reason
    return STOP_DONE + (" and every segment was travelled by two traces" if verified else "")


def explore_team(world, robots: int = 2, *, seed: int = 0, start: str = "dispersed",
                 max_travels: int = 80, kidnap: tuple[int, int] | None = None,
                 verify: bool = True, cap: int = 100_000, appearance: str = "off",
                 out: TextIO | None = sys.stdout, stop: Callable[[], str] | None = None,
                 noise: SimNoise | None = None, kidnap_same_size: bool = False) -> TeamRun:
    """Explore ``world`` with ``robots`` robots sharing one abducer.

    ``kidnap=(robot, n)``: that robot is moved without notice once, on its first arrival
    after at least ``n`` of its travels along a known segment; ``max_travels``: the team's.

    ``verify``: when the map has no unexplored dstate, go on until every
    segment of the map has been travelled by robots of two different traces
    (or no robot of another trace is left): fewest places merges traces in
    unrelated frames wherever their stars allow, and only a robot travelling
    a segment another trace observed can refute a wrong merge (A7 compares
    headings within its own trace). Without it the run stops at the first
    complete map, as the single-robot explorer does.

    ``appearance``: "off", or "hard" / "soft": one panoramic camera renders at
    every arrival's true pose and the abducer gets looks_same /
    looks_different facts (A9) between visits of every robot. ``stop``, asked
    after each visit is abduced, returns why to stop early (a signal) or "". ``noise``: the robots'
    noise; ``kidnap_same_size``: kidnap to a place whose star is as large (A1 cannot tell them apart)."""
    team = Team(world, robots, seed=seed, start=start, kidnap=kidnap, cap=cap,
                appearance=appearance, out=out, noise=noise, kidnap_same_size=kidnap_same_size)
    run = team.run
    while team.queue:
        now, arrival = team.next_arrival()
        result = team.make_visit(arrival, now)
        topo = result.map
        if (why := solvelimit.solve_stop(team.visits - 1, result, team.abducer.conflict_limit,
                                         f"no map explains visit {team.visits - 1}")) is not None:
            run.stopped = why
            break
        run.interrupted = interruption(stop, team.visits - 1)
        if run.interrupted:
            run.stopped = run.interrupted
            break
        todo = unexplored(topo)
        checks = verification_targets(topo, run.obs, run.members) if verify and not todo else []
        if not todo and not checks:
            if team.start_visit_pending(now) or team.tell_apart(result, now, max_travels):
                continue
            run.stopped = done_reason(result, verify and len(run.members) > 1, run.telling,
                                      run.visits, run.obs)
            break
        if team.travels >= team_budget(topo, max_travels, verifying := verify and len(run.members) > 1):
            run.stopped = team_budget_reason(team.travels, topo, max_travels, verifying)
            break
        team.hold_auction(topo, todo, checks, now, max_travels)
        if not team.queue:
            # Nobody travels and nobody won anything: the remaining targets are
            # out of every idle robot's reach through the map.
            run.stopped = STOP_NO_ROBOT if todo else \
                "no robot of another trace can reach a segment left to verify"
            break
    else:
        if not run.stopped:
            run.stopped = "every robot dropped out"
    return run


class Team:
    """The state of one team run: the robots, the queue of arrivals in
    simulated time, the shared abducer and the optional camera."""

    def __init__(self, world, robots: int, *, seed: int, start: str, kidnap: tuple[int, int] | None,
                 cap: int, appearance: str, out: TextIO | None, noise: SimNoise | None = None,
                 kidnap_same_size: bool = False) -> None:
        consts = appearance_consts(appearance)
        self.world = world
        self.noise = noise
        self.kidnap_same_size = kidnap_same_size
        self.cap = cap
        self.out = out
        self.eyes = Eyes(world, seed) if consts else None
        self.rng = np.random.default_rng(np.random.SeedSequence(
            [seed, robots, START_MODES.index(start) if start in START_MODES else 9]))
        places = start_places(world, robots, start, self.rng)
        if kidnap is not None and not 0 <= kidnap[0] < robots:
            raise TeamError(f"kidnap robot {kidnap[0]} does not exist (robots 0..{robots - 1})")
        self.kidnap = kidnap
        self.kidnap_pending = kidnap is not None
        self.seg_of = segment_lookup(world.truth)
        self.run = TeamRun()
        if self.eyes is not None:
            self.run.appearance_scores = self.eyes.tracker.scores
        self.queue: list[tuple[float, int, int, Arrival]] = []
        self._order = 0
        for r, p in enumerate(places):
            self._launch(r, p)
        self.abducer = IncrementalAbducer(consts, conflicts=solvelimit.SOLVE_CONFLICTS)
        self.run.abducer = self.abducer
        self.visits = 0
        self.travels = 0

    def _launch(self, r: int, place: int) -> None:
        """Put robot ``r`` at true place ``place`` (random heading and odometry
        frame) and queue its first visit at time 0."""
        tp = self.world.truth.places[place]
        heading = float(self.rng.uniform(-math.pi, math.pi))
        frame = (float(self.rng.uniform(-FRAME_SHIFT_M, FRAME_SHIFT_M)),
                 float(self.rng.uniform(-FRAME_SHIFT_M, FRAME_SHIFT_M)),
                 float(self.rng.uniform(-math.pi, math.pi)) * FRAME_TURN)
        robot_seed = int(self.rng.integers(2 ** 31))
        agent = TeamAgent(self.world, (tp.x, tp.y, heading), robot_seed, frame, self.noise)
        member = TeamMember(r, agent, robot_seed, place, frame)
        self.run.members.append(member)
        try:
            star = agent.perceive(None)
        except ExploreError as exc:
            member.lost = f"at its start: {exc}"
            return
        pose = agent.robot.pose
        member.busy = True
        self._queue(Arrival(0.0, r, star, None, None, (pose.x, pose.y, pose.theta),
                            len(agent.robot.trajectory) - 1, list(agent.buffer)))

    def _queue(self, arrival: Arrival) -> None:
        heapq.heappush(self.queue, (arrival.time, self._order, arrival.robot, arrival))
        self._order += 1

    def next_arrival(self) -> tuple[float, Arrival]:
        """The earliest queued arrival (its robot is idle again)."""
        now, _, r, arrival = heapq.heappop(self.queue)
        self.run.members[r].busy = False
        return now, arrival

    def start_visit_pending(self, now: float) -> bool:
        """Robots still to make their start visit at this moment."""
        return bool(self.queue) and self.queue[0][0] <= now and self.queue[0][3].travel is None

    def make_visit(self, arrival: Arrival, now: float) -> Result:
        """Turn ``arrival`` into the next visit: its facts (and appearance facts)
        to the abducer, its truth recorded for scoring; the new preferred map."""
        run, v, star = self.run, self.visits, arrival.star
        facts = visit_facts(v, star, arriving_travel(star, arrival.travel, arrival.heading))
        if self.eyes is not None:
            self.eyes.look(v, len(star.dstates), arrival.true_pose, facts)
        self._record_truth(arrival, now)
        result, facts, split = add_visit_online(self.abducer, facts, count=False, cap=self.cap,
                                                out=None, so_far=run.obs)
        if split:      # a new trace (a kidnap, maybe): the travel is no way in
            run.cuts.append(v)
            run.visits[v].arrival_heading = None
        if self.out:
            progress(self.out, v, arrival.robot, now, result, split)
        run.obs.extend(facts)
        run.results.append(result)
        member = run.members[arrival.robot]
        member.visit, member.star, member.claim = v, star, None
        member.visits.append(v)
        run.end_time = now
        self.visits += 1
        return result

    def _record_truth(self, arrival: Arrival, now: float) -> None:
        """Where the visit truly was, and which true segments are now covered."""
        run, v, truth = self.run, self.visits, self.world.truth
        run.visits.append(VisitRecord(v, arrival.star, arrival.star.center, arrival.true_pose[:2],
                                      arrival.trajectory_index, arrival.scans, arrival.heading))
        run.robot_of.append(arrival.robot)
        run.time_of.append(now)
        run.true_place_of.append(truth.place_at(*arrival.true_pose[:2], radius=VISIT_RADIUS_M))
        if arrival.kidnapped_to is not None:
            run.kidnap_visit = v
        if arrival.true_segment is not None and arrival.true_segment in self.seg_of:
            run.covered.add(self.seg_of[arrival.true_segment])
            if run.cover_time is None and len(run.covered) == len(truth.segments):
                run.cover_time, run.cover_travels = now, self.travels

    def hold_auction(self, topo: TopoMap, todo: list[tuple[int, int]], checks: list[Check],
                     now: float, max_travels: int) -> None:
        """The market: idle robots bid for the free targets (unexplored dstates,
        or verification segments when none is left); each winner departs."""
        run = self.run
        idle = [m for m in run.members if not m.busy and not m.lost and m.visit is not None]
        claimed = {(topo.place_of[m.claim[0]], topo.place_dstate(*m.claim))
                   for m in run.members if m.busy and m.claim}
        graph = map_graph(topo, run.obs)
        if todo:
            targets = [Target((p, d), ((p, 0.0),)) for p, d in todo if (p, d) not in claimed]
            awards = [(a.robot, a.target) for a in
                      sequential_auction(graph, {m.index: topo.place_of[m.visit] for m in idle}, targets)] \
                if targets and idle else []
        else:
            trace = run.obs.trace_starts()
            awards = eligible_auction(graph, {m.index: (topo.place_of[m.visit], trace[m.visit]) for m in idle},
                                      [c for c in checks if not claimed & set(c[1])])
        if awards:
            run.auctions += 1
        for robot, target in awards:
            if self.travels >= max_travels:
                break
            self._send(run.members[robot], topo, graph, target, now)

    def tell_apart(self, result: Result, now: float, max_travels: int) -> bool:
        """When the preferred map is not unique and has nothing left to
        explore: the idle robot whose visit starts the shortest route telling
        the equally preferred maps apart (:mod:`bridge.agents.disambiguate`;
        of one length a sure one, then the lowest robot) drives its first
        travel. False when none does, the disambiguating travels are spent or
        the team's travels are."""
        run = self.run
        if (result.unique or run.telling >= MAX_DISAMBIGUATING_TRAVELS
                or self.travels >= max_travels):
            return False
        found = [(tell, m) for m in run.members if not (m.busy or m.lost or m.visit is None)
                 and (tell := ambiguity_departure(result.optimal, m.visit)) is not None]
        if not found:
            return False
        tell, m = min(found, key=lambda f: (f[0].travels, not f[0].sure, f[1].index))
        run.telling += 1
        if self.out:
            print(f"visit {m.visit}: the preferred map is not unique; robot {m.index} leaves along dstate "
                  f"{tell.dstate}: {tell.why()}", file=self.out)
        topo = result.map
        self._go(m, topo, topo.place_dstate(m.visit, tell.dstate), (m.visit, tell.dstate), now)
        return True

    def _send(self, m: TeamMember, topo: TopoMap, graph: dict, target: tuple[int, int],
              now: float) -> None:
        """Robot ``m`` takes the first step of its way to ``target``."""
        self._go(m, topo, first_step(topo, graph, topo.place_of[m.visit], target), target, now)

    def _go(self, m: TeamMember, topo: TopoMap, place_d: int, target: tuple[int, int],
            now: float) -> None:
        """Robot ``m`` departs along place dstate ``place_d`` of its place
        (towards ``target``, which it claims), kidnapped on the way when due."""
        here = topo.place_of[m.visit]
        if m.clock < now:
            m.waited += now - m.clock
        do_kidnap = (self.kidnap_pending and m.index == self.kidnap[0] and m.travels >= self.kidnap[1]
                     and known_segment(topo, here, place_d))
        arrival = self._depart(m, topo, place_d, target, do_kidnap)
        self.travels += 1
        if arrival is None:
            return
        if arrival.kidnapped_to is not None:
            self.kidnap_pending = False
        self._queue(arrival)

    def _depart(self, m: TeamMember, topo: TopoMap, place_d: int, target: tuple[int, int],
                do_kidnap: bool) -> Arrival | None:
        """Send robot ``m`` along place dstate ``place_d`` of its place; simulate the
        whole travel now and return its arrival (None if the robot dropped out)."""
        agent, v = m.agent, m.visit
        i = topo.visit_dstate(v, place_d)
        start_index = len(agent.robot.trajectory) - 1
        m.travels += 1
        m.claim = (target[0], target[1])
        try:
            length, heading = agent.depart(m.star, m.star.dstates[i])
        except ExploreError as exc:
            m.lost, m.claim = f"after visit {v}: {exc}", None
            return None
        true_seg = true_departure(self.world, agent, start_index)
        kidnapped_to = None
        if do_kidnap:
            here = self.world.truth.place_at(agent.robot.pose.x, agent.robot.pose.y, radius=2.0)
            kidnapped_to, pose = kidnap_destination(self.world, here if here is not None else -1, self.rng,
                                                    same_size=self.kidnap_same_size)
            agent.relocate(pose)
        try:
            arrived = agent.perceive(heading)
            arriving_travel(arrived, (v, i, length), heading)    # a star with no dstate it arrived on
        except ExploreError as exc:
            m.lost, m.claim = f"after visit {v}: {exc}", None
            return None
        pose = agent.robot.pose
        m.busy = True
        return Arrival(m.clock, m.index, arrived, (v, i, length), heading, (pose.x, pose.y, pose.theta),
                       len(agent.robot.trajectory) - 1, list(agent.buffer), true_seg, kidnapped_to)


def progress(out: TextIO, v: int, robot: int, now: float, result: Result, split: bool) -> None:
    """One line per visit: who made it, when, and the preferred map's size."""
    if split:
        print(f"visit {v}: no map explains it; splitting the trace here "
              f"(robot {robot} was moved without notice)", file=out)
    topo = result.map
    head = f"visit {v:3d} (robot {robot}, {now:6.1f} s): "
    if topo is None:
        step_line(out, head + "no map explains the observations")
        return
    step_line(out, head + f"{topo.num_places} places, {topo.num_paths} paths, {topo.num_segments} segments, "
                   f"{len(unexplored(topo))} unexplored" + ("" if result.unique else " (preferred map not unique)"))
