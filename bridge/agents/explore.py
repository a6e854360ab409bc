"""Online exploration of a simulated world: sim -> perception -> facts -> abducer.

The loop of SPEC section 5 (``python -m bridge explore``):

1. at a place neighbourhood, the robot's local perceptual model (built by
   ``perception`` from the scans of its approach and of the place) gives the
   small-scale star, numbered from the arrival heading;
2. the visit's facts (star, headings in the odometry frame, the travel that
   arrived and its odometric length) go to the incremental abducer;
3. from the current preferred map, the robot picks the nearest place node
   (through the map) that has a travelable dstate without a segment, and
   leaves along the first dstate of the way there, by its control law,
   until perception says it has entered the next place neighbourhood;
4. it stops when the preferred map has no travelable dstate without a
   segment (known from the map, never from the world's ground truth), then
   scores the map against the ground truth.

Every fact comes from ``perception`` on the simulated scans and odometry; the
world's ground truth is read only to score the final map and to draw.
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Callable, Collection, Sequence, TextIO

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.online import add_visit_online, interruption
from bridge.agents import donechecks, positions, solvelimit
from bridge.agents.disambiguate import (
    MAX_DISAMBIGUATING_TRAVELS,
    STOP_AMBIGUOUS_BUDGET,
    ambiguity_departure,
    not_unique_reason,
)
from bridge.agents.eyes import Eyes, appearance_consts
from bridge.agents.navigation import (
    STOP_UNREACHABLE,
    budget_reason,
    next_departure,
    no_departure_reason,
    seen_dstates,
    travel_budget,
)
from bridge.agents.robot import ExploreError, SimRobotAgent, arriving_travel
from bridge.facts.schema import TRAVEL_LAWS, Observations
from bridge.facts.visit import position_fact, visit_facts
from sim.noise import SimNoise


@dataclass
class VisitRecord:
    """What the robot saw at one visit (odometry frame) and where it truly was."""

    visit: int
    star: object                     # perception.star.Star
    center: tuple[float, float]
    true_xy: tuple[float, float]
    trajectory_index: int
    scans: list = field(default_factory=list)   # (perception Scan, Pose) behind its LPM
    arrival_heading: float | None = None         # corridor axis on arrival, rad (None: the start)


@dataclass
class Exploration:
    """The outcome of :func:`explore_world`."""

    obs: Observations = field(default_factory=Observations)
    visits: list[VisitRecord] = field(default_factory=list)
    results: list = field(default_factory=list)      # Result after each visit
    counts: list[int | None] = field(default_factory=list)
    capped: list[bool] = field(default_factory=list)
    stopped: str = ""
    interrupted: str = ""                             # why a signal stopped it early, or ""
    robot: object = None                              # the sim Robot (trajectories)
    appearance_scores: dict = field(default_factory=dict)  # (u, v) -> panorama match score
    cuts: list[int] = field(default_factory=list)    # visits where the trace was split
    telling: int = 0                                  # travels driven to tell optimal maps apart
    consts: dict[str, int] | None = None              # the abducer's constants beyond the defaults
    most_conflicts: int = 0                           # the most conflicts one solve took (solvelimit)
    laws_open: list[int] = field(default_factory=list)  # visits named mp_open at the end (M1o re-read)

    @property
    def unreachable(self) -> bool:
        """It stopped with unexplored dstates it could not reach through the map."""
        return self.stopped.startswith(STOP_UNREACHABLE)

    def add_result(self, result) -> None:
        """Keep a visit's result and its candidate count."""
        self.results.append(result)
        self.counts.append(result.candidates)
        self.capped.append(result.capped)


def _arrive(agent: SimRobotAgent, left, heading: float | None, v: int, run: Exploration):
    """Visit ``v``'s star and facts; None (the stop reason in ``run``) when
    perception fails after the start (at the start the error is raised)."""
    try:
        star = agent.perceive(heading)
        facts = visit_facts(v, star, arriving_travel(star, left, heading))
        if positions.POSITIONS:
            facts.positions = [position_fact(v, star.center)]
        return star, facts
    except ExploreError as exc:
        if v == 0:
            raise                  # nothing explored: the caller reports the start
        run.stopped = f"at visit {v}: {exc}"
        return None


def _arrival_dstate(facts, v: int) -> int:
    """The dstate of visit ``v`` the travel arriving at it arrived on."""
    return next(t.arrival for t in facts.travels if t.to_visit == v)


#: Metres: a travel whose arrival centre lies this close to the centre of the
#: place it left never left it (after a false stop the robot came back the way
#: it went: on a development world a 0.8 m "travel" from a T to itself made a
#: false place, and the map grew to the travel cap).
RETURNED_M = 2.0


def judged_dstate(topo, v: int, star, i: int):
    """Dstate ``i`` of visit ``v``'s ``star`` as the preferred map judges it:
    where the visit read no travel law but the map holds its law misread
    (M1o), the robot drives the map's law. ExploreError when neither reads a
    law the robot can follow (never drive a law that is not one)."""
    d = star.dstates[i]
    if d.law in TRAVEL_LAWS or topo is None or v not in topo.place_of:
        return d
    try:
        law = topo.stars[topo.place_of[v]][topo.place_dstate(v, i)]
    except ValueError:     # the map judges this dstate spurious: no place law to drive
        law = d.law
    if law not in TRAVEL_LAWS:
        raise ExploreError(f"visit {v}'s dstate {i} reads no control law a travel can follow ({d.law})")
    return d._replace(law=law)


def drive_dstate(agent: SimRobotAgent, star, d) -> tuple[float, float]:
    """Travel along dstate ``d`` of ``star`` (the place the robot is at):
    ``agent.depart``, driven once more from the place centre when the travel
    ended back in the place it left; ExploreError when it does so twice."""
    for _ in range(2):
        length, heading = agent.depart(star, d)
        if math.dist(agent.star.center, star.center) >= RETURNED_M:
            return length, heading
    raise ExploreError(f"the travel along heading {math.degrees(d.heading_rad):.0f} deg came back "
                       f"to the place it left, twice")


def stop_reason(result, topo, visits: Sequence[VisitRecord] = (), obs: Observations | None = None,
                laws_open: Collection[int] = ()) -> str:
    """Why nothing is left to drive: :func:`no_departure_reason`; a map that
    would be complete but that one of the checks before done doubts
    (:func:`bridge.agents.donechecks.doubt`: a missed revisit, a law re-read
    at a ``laws_open`` visit and not confirmed, a star without its way in, a
    short cycle its travels ``obs`` do not close, a dead end that saw open
    space) says why; and when the preferred map is not unique, that first (a
    run that ends ambiguous or untrusted says so, never that it is done)."""
    reason = donechecks.checked(no_departure_reason(topo), topo, visits, obs, laws_open)
    return reason if result.unique else not_unique_reason(reason)


def _telling(result, v: int, run: Exploration, out: TextIO | None) -> int | None:
    """The dstate of visit ``v`` that starts a route telling the equally
    preferred maps apart (:mod:`bridge.agents.disambiguate`), counted in
    ``run.telling``; None (``run.stopped`` set) when there is none or the
    disambiguating travels are spent."""
    topo = result.map
    tell = None if result.unique else ambiguity_departure(result.optimal, v)
    if tell is None:
        run.stopped = stop_reason(result, topo, run.visits, run.obs, run.laws_open)
        return None
    if run.telling >= MAX_DISAMBIGUATING_TRAVELS:
        run.stopped = STOP_AMBIGUOUS_BUDGET.format(n=MAX_DISAMBIGUATING_TRAVELS)
        return None
    run.telling += 1
    if out:
        print(f"visit {v}: the preferred map is not unique; leaving along dstate {tell.dstate}: "
              f"{tell.why()}", file=out)
    return tell.dstate


def _choose_departure(result, v: int, facts, run: Exploration, max_travels: int,
                      out: TextIO | None) -> int | None:
    """The dstate of visit ``v`` to leave along: towards the nearest
    unexplored dstate of the preferred map; when it has none and is not
    unique, along a route that tells the optimal maps apart; a visit judged a
    phantom place (misperception) is no place, and a visit whose way on is a
    dstate it is judged to have missed cannot drive it: back the way it came.
    None when the run ends here (``run.stopped`` says why)."""
    topo = result.map
    here = topo.place_of.get(v)
    seen = seen_dstates(topo, v)
    plan = next_departure(topo, here, seen) if here is not None else None
    blind = plan is None and seen is not None and next_departure(topo, here) is not None
    telling = None
    if plan is None and here is not None and not blind:
        telling = _telling(result, v, run, out)
        if telling is None:
            return None
    if v >= travel_budget(topo, max_travels):
        run.stopped = budget_reason(v, topo, max_travels)
        return None
    if telling is not None:
        return telling
    return topo.visit_dstate(v, plan[0]) if plan is not None else _arrival_dstate(facts, v)


def _solve_stopped(run: Exploration, abducer: IncrementalAbducer, result, v: int) -> bool:
    """Whether the run ends at visit ``v``'s solve (then ``run.stopped`` says
    why): the conflict limit stopped it (:mod:`bridge.agents.solvelimit`), or
    no map explains the visit. Keeps the most conflicts one solve took."""
    run.most_conflicts = abducer.most_conflicts
    why = solvelimit.solve_stop(v, result, abducer.conflict_limit, f"no map explains visit {v}")
    run.stopped = why or run.stopped
    return why is not None


#: Whether the one-robot explorer, when no map explains a visit, first lets
#: the abducer judge one control law of its latest visits misread (kind M1o,
#: :mod:`bridge.abduce.reread`) and splits the trace only when that fails
#: (issue 13, session 11). Not used with misperception on (M1 and M1b are
#: then on everywhere). Off: on held-out FRESH11 (session 11) it turned
#: ``wild-office:3:13001:3``'s unfinished wrong map (15 places for 8, two
#: splits, said not done) into a wrong map called unique and done (7 for 8).
#: Session 12: that re-read was right (every visit at its true place); the
#: map lacked a corridor a star without its way in hid (now said by
#: :mod:`bridge.agents.wayin`), and a finished map may not rest on an
#: unconfirmed re-read (:mod:`bridge.agents.rereadguard`). Still off: on the
#: develop worlds it gained no true map (docs/results/heldout-and-noise.md,
#: "Issue 13, session 12: why the re-read said done").
#: Session 14: **on**. With session 13's refuting of merges on by default,
#: develop ``random-office:5:3003`` splits its trace at visit 39 (visit 37
#: read true place 19's south corridor ``none`` from scans smeared by the
#: heading drift of a look around a hall); the re-read judges
#: ``misperceived(37,branch(1))`` there and the run ends with the true map.
#: It fires only where a split would be made (elsewhere the run is the run
#: with it off); docs/results/heldout-and-noise.md, "Issue 13 (random offices 5-6), session 14".
REREAD = True


def explorer_consts(appearance: str = "off", misperception: bool = False,
                    noise: SimNoise | None = None) -> dict[str, int] | None:
    """The abducer constants of one robot's exploration (None: the
    encoding's defaults): appearance's (A9), misperception's, and with
    :data:`positions.POSITIONS` the visit positions' P1 for ``noise``'s odometry.
    (A re-read adds M1o's ``mp_laws`` only when it opens a law, so a run
    that never needs one grounds main's program.)"""
    consts = dict(appearance_consts(appearance) or {})
    if misperception:
        consts["misperception"] = 1
    if positions.POSITIONS:
        consts.update(positions.position_consts(noise))
    return consts or None


def _rereads(reread: bool | None, misperception: bool) -> bool:
    """Whether the explorer re-reads a law before a split: ``reread``
    (None: :data:`REREAD`), never with misperception's full kinds on."""
    return (REREAD if reread is None else reread) and not misperception


def explore_world(world, *, seed: int = 0, max_travels: int = 80, count: bool = True,
                  cap: int = 100_000, out: TextIO | None = sys.stdout,
                  appearance: str = "off", stop: Callable[[], str] | None = None,
                  noise: SimNoise | None = None, misperception: bool = False,
                  reread: bool | None = None) -> Exploration:
    """Explore ``world`` (a sim World) until the preferred map has nothing left.
    ``appearance``: "off" (laser only), or "hard" / "soft": a panorama at each
    visit, "looks the same" a constraint or a preference (A9). ``stop``, asked
    after each visit, returns why to stop early (a signal; ``interrupted`` is
    set), or "". ``noise``: the simulated robot's noise (default: landed).
    ``misperception``: the abducer may judge observations wrong (asp/misperception.lp).
    ``reread`` (None: :data:`REREAD`): before a trace split, re-read one law (M1o)."""
    agent = SimRobotAgent(world, seed, noise)
    eyes = Eyes(world, seed) if appearance_consts(appearance) else None
    consts = explorer_consts(appearance, misperception, noise)
    abducer = IncrementalAbducer(consts, conflicts=solvelimit.SOLVE_CONFLICTS)
    run = Exploration(robot=agent.robot, consts=consts)
    if eyes is not None:
        run.appearance_scores = eyes.tracker.scores
    left: tuple[int, int, float] | None = None     # (from visit, dstate, length m)
    arrival_heading: float | None = None
    for v in range(max_travels + 1):
        arrived = _arrive(agent, left, arrival_heading, v, run)
        if arrived is None:
            break
        star, facts = arrived
        pose = agent.robot.pose
        if eyes is not None:
            eyes.look(v, len(star.dstates), (pose.x, pose.y, pose.theta), facts)
        run.visits.append(VisitRecord(v, star, star.center, (pose.x, pose.y),
                                      len(agent.robot.trajectory) - 1, list(agent.buffer), arrival_heading))
        result, facts, split = add_visit_online(abducer, facts, count=count, cap=cap, out=out,
                                                so_far=run.obs, reread=_rereads(reread, misperception))
        result = donechecks.refuted(abducer, result, donechecks.travels_of(run.obs, facts), run.visits, out)
        if split:
            run.cuts.append(v)
        run.consts = abducer.consts if abducer.laws_open else run.consts   # mp_laws=1 once re-read (M1o)
        run.laws_open = sorted(abducer.laws_open)
        run.obs.extend(facts)
        run.add_result(result)
        if _solve_stopped(run, abducer, result, v):
            break
        run.interrupted = interruption(stop, v)
        if run.interrupted:
            run.stopped = run.interrupted
            break
        i = _choose_departure(result, v, facts, run, max_travels, out)
        if i is None:
            break
        try:
            length, arrival_heading = drive_dstate(agent, star, judged_dstate(result.map, v, star, i))
        except ExploreError as exc:
            run.stopped = f"after visit {v}: {exc}"
            break
        left = (v, i, length)
    return run
