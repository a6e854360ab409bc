"""``python -m bridge explore --mode views``: the classic view-based SSH
exploration in the simulator (SPEC sections 3 and 5, the seed's section 4.4).

The robot is the same as in the LPM mode (:class:`bridge.agents.robot.SimRobotAgent`):
it detects place neighbourhoods and reads each place's star with
``perception``, travels by control laws, and stops in the next place. What it
*writes down* is different: the classic SSH keeps no local perceptual model,
only a small discrete **view** at every distinctive state (dstate) it faces,
and the **action** between two steps (SPEC section 3):

* **Dstates at a place** are the dstates of the perceived star (each path
  fragment gives two, its ``reverse_index`` is the ``turn_around`` partner).
* **The view** facing a dstate of heading ``h`` says which of *left*, *ahead*
  and *right* are open corridors, as the letters ``l``, ``a``, ``r`` in that
  order (``blocked`` when none is), the format of
  :func:`bridge.synthetic.viewgen.grid_view`. A side is open when the star has a
  travelable dstate (law midline / leftwall / rightwall) whose heading lies
  within :data:`VIEW_TOL_DEG` of ``h + 90`` (left), ``h`` (ahead) or
  ``h - 90`` degrees (right). On a grid of hallways (ACES) this gives exactly
  the views of ``bridge.synthetic.viewgen.aces_world``. The view never names a place or
  a heading: it is all the classic mode sees.
* **Turns**: at every place, the last one included, the robot turns to every
  dstate in the order :func:`bridge.synthetic.viewworld.plan_turns` gives (turn_right to
  the next dstate clockwise, turn_left to the previous one, turn_around to the
  reverse, with a turn_around between the two directions of each fragment),
  physically turning to each dstate's heading, and writes one ``act`` and one
  ``view`` per turn. A turn_left/turn_right whose target is the reverse of the
  dstate faced is written ``turn_around`` (it is one: V7 says a side turn ends
  on another path). A travel writes ``act(T, travel)``.
* **Steering**: the classic map has no stars to say which corridor is still
  unexplored, so the robot steers by the LPM-mode map, built in parallel from
  the same perception and refuted as the one-robot explorer's
  (:mod:`bridge.agents.donechecks`): it leaves along the nearest unexplored
  dstate (:func:`bridge.agents.navigation.next_departure`) and stops when that
  map has no travelable dstate without a segment (done when no check before
  done doubts it), or after ``max_travels``. The LPM facts only steer (and
  give the comparison count); the facts written and scored are the view facts.
* **Re-aiming**: the odometry heading drifts while the robot turns (about a
  full circle per place), so before a travel it re-reads the star from the
  scans it took at the place centre while turning and leaves along the
  corridor of that star nearest the planned heading (:func:`aim`); without
  this the robot ran into the round atrium's wall on ACES.
* **Counting**: after each travel and the turns at the place it reached (the seed's
  rows, as ``bridge.synthetic.viewmeasure.measure``), the view facts' candidate maps are
  counted (``asp/views.lp``, :func:`bridge.abduce.views.solve_views`, ``v_display=0``) up to the cap.

map.json in this mode (SPEC section 6 keys): ``places`` are the classes of
steps of the preferred map, ``id`` the first step, ``visits`` the first steps
of the visits (runs of steps joined by turns) at the place, ``star`` the
views of the place's dstates in the order they were first seen. ``paths`` and
``segments`` are read from the shown atoms ``on_path/4`` and ``segment/4`` of
``asp/views.lp``: a segment is an observed travel (A3 is not imposed), each
undirected segment listed once (the travel back from (Q, reverse E) to
(P, reverse D) is the same segment, reverses known from the turn_arounds);
a path lists its places along its ``pos`` direction (a linear extension of
the order its segments give), only paths with a segment are listed and
counted. ``truth.correct`` says the preferred map has the true numbers of
places, paths and segments **and** identifies the steps as the robot truly
faced them (true place and true dstate from the simulator's pose, used only
for scoring).
"""
from __future__ import annotations

import math
import sys
from dataclasses import dataclass, field
from typing import Any, Callable, NamedTuple, TextIO

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.online import add_visit_online, interruption
from bridge.abduce.views import solve_views
from bridge.agents import donechecks, solvelimit
from bridge.agents.explore import Exploration, VisitRecord
from bridge.agents.eyes import panorama_signature
from bridge.agents.navigation import STOP_DONE, next_departure, no_departure_reason
from bridge.agents.robot import ExploreError, SimRobotAgent, arriving_travel
from bridge.facts.schema import TRAVEL_LAWS, Act, Observations, View
from bridge.facts.visit import visit_facts
from bridge.synthetic.viewworld import ViewPlace, plan_turns
from perception.angles import angle_diff
from perception.detector import DetectorConfig, star_from_scans
from perception.lpm import Pose, make_scan
from perception.radial import view_code
from sim.camera import Camera
from sim.control import turn_to
from sim.noise import SimNoise

#: A side of a dstate's heading is open when a travelable dstate lies within
#: this many degrees of it.
VIEW_TOL_DEG = 30.0

#: Before a travel, the corridor re-read at the place centre must lie within
#: this many degrees of the planned heading (see :func:`aim`).
AIM_TOL_DEG = 35.0

#: Where the views come from: the laser star (left/ahead/right open), or the
#: panoramic camera's radial-edge view code (perception.radial.view_code).
VIEW_SOURCES = ("laser", "camera")
STOP_VIEWS_DONE = "the steering map has no travelable dstate without a segment"

#: Candidate maps are counted up to this many (SPEC section 3).
DEFAULT_CAP = 100_000


def view_of(star, i: int, tol_deg: float = VIEW_TOL_DEG) -> str:
    """The classic view facing dstate ``i`` of a perceived star: which of
    left, ahead, right are open corridors (``l``, ``a``, ``r``), ``blocked``
    when none is."""
    h = star.dstates[i].heading_rad
    tol = math.radians(tol_deg)
    open_headings = [d.heading_rad for d in star.dstates if d.law in TRAVEL_LAWS]
    text = "".join(ch for ch, off in (("l", math.pi / 2), ("a", 0.0), ("r", -math.pi / 2))
                   if any(angle_diff(g, h + off) <= tol for g in open_headings))
    return text or "blocked"


def view_place(star, name: str = "here"):
    """The star as a :class:`bridge.synthetic.viewworld.ViewPlace`: dstates ``"0".."k-1"``
    in the star's clockwise order, their views, and the reverse partners."""
    k = len(star.dstates)
    reverse = {str(i): str(d.reverse_index) for i, d in enumerate(star.dstates)
               if d.reverse_index != i and 0 <= d.reverse_index < k}
    return ViewPlace(name, tuple(str(i) for i in range(k)),
                     tuple(view_of(star, i) for i in range(k)), reverse)


def turn_plan(star, facing: int, leave: int | None) -> list[tuple[str, int]]:
    """The turns at a place, as (action, dstate faced after it): every dstate
    faced, the two directions of each fragment joined by a turn_around, ending
    facing ``leave`` (anywhere when None). A side turn onto the reverse of the
    dstate faced is written turn_around."""
    place = view_place(star)
    out: list[tuple[str, int]] = []
    cur = facing
    for action in plan_turns(place, str(facing), None if leave is None else str(leave)):
        nxt = int(place.turn(str(cur), action))  # type: ignore[arg-type]
        if action != "turn_around" and star.dstates[cur].reverse_index == nxt:
            action = "turn_around"
        out.append((action, nxt))
        cur = nxt
    return out


@dataclass
class StepRecord:
    """One step of the classic exploration: the visit it belongs to, the star
    dstate faced, the view written, and (for scoring only) the true node."""

    step: int
    visit: int
    dstate: int
    view: str
    true_node: tuple[int, int] | None = None


@dataclass
class ViewsExploration:
    """The outcome of :func:`explore_views_world`.

    ``counts[k]``/``capped[k]``: view-mode candidate maps after k travels and
    the turns at the place reached; ``lpm_counts[k]``: the LPM-mode count of
    the steering map after the same k travels (None when not counted).
    ``steering`` is the LPM-mode :class:`bridge.agents.explore.Exploration` (its
    visits, robot and facts), used for steering and pictures only."""

    obs: Observations = field(default_factory=Observations)
    steps: list[StepRecord] = field(default_factory=list)
    counts: list[int | None] = field(default_factory=list)
    capped: list[bool] = field(default_factory=list)
    lpm_counts: list[int | None] = field(default_factory=list)
    lpm_capped: list[bool] = field(default_factory=list)
    steering: Any = None
    stopped: str = ""
    interrupted: str = ""                 # why a signal stopped the run early, or ""

    @property
    def travels(self) -> int:
        """Travel actions done."""
        return sum(1 for a in self.obs.acts if a.action == "travel")

    def true_identification(self) -> dict[int, int] | None:
        """Step -> first step that faced the same true dstate (None when the
        world has no ground truth or a step's true node is unknown)."""
        first: dict[tuple[int, int], int] = {}
        out: dict[int, int] = {}
        for rec in self.steps:
            if rec.true_node is None:
                return None
            out[rec.step] = first.setdefault(rec.true_node, rec.step)
        return out


def aim(scans: list, heading: float, max_off_deg: float = AIM_TOL_DEG) -> float:
    """The heading to leave along, re-read after the turns: the classic
    exploration turns a full circle or more at every place, and the odometry
    heading drifts while it turns, so the star read on arrival no longer
    points exactly down its corridors. The star perceived from the scans
    taken at the place centre while turning (one frame, after the drift) has
    the same corridor within ``max_off_deg`` of the planned heading; leave
    along its heading. Falls back to ``heading`` when none matches."""
    if not scans:
        return heading
    last = scans[-1][1]
    fresh = star_from_scans(scans, (last.x, last.y), None, DetectorConfig())
    if fresh is None:
        return heading
    near = [d.heading_rad for d in fresh.dstates if d.law in TRAVEL_LAWS
            and angle_diff(d.heading_rad, heading) <= math.radians(max_off_deg)]
    return min(near, key=lambda h: angle_diff(h, heading)) if near else heading


def _true_node(world, robot, visit_xy: tuple[float, float]) -> tuple[int, int] | None:
    """The true (place, dstate) the robot faces now: scoring only."""
    truth = world.truth
    if truth is None:
        return None
    place = truth.place_at(*visit_xy, radius=2.0)
    if place is None:
        return None
    return place, truth.dstate_at(place, robot.pose.theta)


def explore_views_world(world, *, seed: int = 0, max_travels: int = 60,
                        cap: int = DEFAULT_CAP, count: bool = True, count_lpm: bool = True,
                        views: str = "laser", out: TextIO | None = sys.stdout,
                        stop: Callable[[], str] | None = None,
                        noise: SimNoise | None = None) -> ViewsExploration:
    """Explore ``world`` the classic way: turn to every dstate at each place,
    then travel along the dstate the steering (LPM-mode) map picks; write
    view/act facts and count the view-mode candidate maps after each travel.

    ``views``: ``laser`` (:func:`view_of`: which of left, ahead, right are
    open), or ``camera``: a panorama rendered at the place centre (the
    robot's true pose there), its radial-edge view code
    (:func:`perception.radial.view_code`, rotation invariant, so every
    dstate of a visit gets the same view). ``stop``, asked after each visit,
    returns why to stop early (a signal) or ""; ``noise``: the robot's noise."""
    if views not in VIEW_SOURCES:
        raise ValueError(f"views must be one of {', '.join(VIEW_SOURCES)}, not {views!r}")
    explorer = _ClassicExplorer(world, seed, cap=cap, count_lpm=count_lpm, views=views, noise=noise)
    for v in range(max_travels + 1):
        here = explorer.arrive(v)
        leave = explorer.departure(v, here.result, max_travels)
        explorer.turn_through(v, here, leave)
        explorer.count_views(v, here.result, count, out)
        if leave is None:
            break
        explorer.run.interrupted = interruption(stop, v)
        if explorer.run.interrupted:
            explorer.run.stopped = explorer.run.interrupted
            break
        if not explorer.travel(v, here.star, leave):
            break
    return explorer.run


class _Here(NamedTuple):
    """A visit as the classic exploration arrives: the star perceived, the
    dstate faced, the steering abducer's result after it, and the robot's
    true position on arrival (scoring only)."""

    star: Any
    facing: int
    result: Any
    xy: tuple[float, float]


class _ClassicExplorer:
    """The state of :func:`explore_views_world` between its steps: the robot,
    the optional camera and the view it gave at this place, the steering
    (LPM-mode) abducer and its exploration, the view facts so far (``run``),
    the travel being done (from visit, dstate, length m) and its arrival
    heading, and the scans taken at the place centre while turning."""

    def __init__(self, world, seed: int, *, cap: int, count_lpm: bool, views: str, noise: SimNoise | None) -> None:
        self.world = world
        self.cap, self.count_lpm = cap, count_lpm
        self.agent = SimRobotAgent(world, seed, noise)
        self.camera = Camera(world, seed=seed) if views == "camera" else None
        self.camera_view = ""
        self.abducer = IncrementalAbducer(conflicts=solvelimit.SOLVE_CONFLICTS)
        self.steer = Exploration(robot=self.agent.robot)
        self.run = ViewsExploration(steering=self.steer)
        self.left: tuple[int, int, float] | None = None
        self.arrival_heading: float | None = None
        self.here_scans: list = []

    def arrive(self, v: int) -> _Here:
        """Perceive visit ``v``, the dstate it faces (the arrival dstate, or at
        the start the one nearest the odometry heading), and add its facts
        to the steering abducer."""
        agent, left = self.agent, self.left
        star = agent.perceive(self.arrival_heading)
        facts = visit_facts(v, star, arriving_travel(star, left, self.arrival_heading))
        if left is not None:
            facing = facts.travels[0].arrival
        else:
            theta = agent.robot.odom.theta
            facing = min(range(len(star.dstates)),
                         key=lambda i: (angle_diff(star.dstates[i].heading_rad, theta), i))
        pose = agent.robot.pose
        self.steer.visits.append(VisitRecord(v, star, star.center, (pose.x, pose.y),
                                             len(agent.robot.trajectory) - 1, list(agent.buffer), self.arrival_heading))
        result, facts, split = add_visit_online(self.abducer, facts, count=self.count_lpm, cap=self.cap,
                                                out=None)
        result = donechecks.refuted(self.abducer, result, donechecks.travels_of(self.steer.obs, facts),
                                    self.steer.visits)
        if split:
            self.steer.cuts.append(v)
        self.steer.obs.extend(facts)
        self.steer.add_result(result)
        self.run.lpm_counts.append(result.candidates)
        self.run.lpm_capped.append(result.capped)
        return _Here(star, facing, result, (pose.x, pose.y))

    def departure(self, v: int, result, max_travels: int) -> int | None:
        """The dstate of visit ``v`` to leave along, as the steering map picks
        it; None (with the stop reason) when the exploration ends here."""
        topo = result.map
        if (why := solvelimit.solve_stop(v, result, self.abducer.conflict_limit,
                                         f"the steering (LPM) map explains no map at visit {v}")) is not None:
            self.run.stopped = why
            return None
        plan = next_departure(topo, topo.place_of[v])
        if plan is None:   # STOP_DONE, when no check doubts it, keeps the message it always had
            reason = donechecks.checked(no_departure_reason(topo), topo, self.steer.visits, self.steer.obs)
            self.run.stopped = STOP_VIEWS_DONE if reason == STOP_DONE else f"the steering map: {reason}"
            return None
        if v == max_travels:
            self.run.stopped = f"stopped after {max_travels} travels"
            return None
        return topo.visit_dstate(v, plan[0])

    def turn_through(self, v: int, here: _Here, leave: int | None) -> None:
        """At the place centre, face every dstate of the star (the turn plan
        ending at ``leave``), writing a view per step and an act per turn."""
        agent = self.agent
        agent.goto(here.star.center)
        if self.camera is not None:
            at = agent.robot.pose
            self.camera_view = view_code(panorama_signature(self.camera, (at.x, at.y, at.theta)))
        self.here_scans.clear()
        self.face(here.star, here.facing, v, here.xy)
        for action, nxt in turn_plan(here.star, here.facing, leave):
            self.run.obs.acts.append(Act(len(self.run.steps) - 1, action))
            self.face(here.star, nxt, v, here.xy)

    def face(self, star, i: int, visit: int, visit_xy: tuple[float, float]) -> None:
        """Turn to dstate ``i`` of the star, keep the scan taken there, and
        write the step's view."""
        robot, run = self.agent.robot, self.run
        turn_to(robot, star.dstates[i].heading_rad)
        s, o = robot.scan, robot.odom
        self.here_scans.append((make_scan(s.ranges, s.angles, s.max_range), Pose(o.x, o.y, o.theta)))
        t = len(run.steps)
        view = self.camera_view if self.camera is not None else view_of(star, i)
        run.steps.append(StepRecord(t, visit, i, view, _true_node(self.world, robot, visit_xy)))
        run.obs.views.append(View(t, view))

    def count_views(self, v: int, result, count: bool, out: TextIO | None) -> None:
        """Count the view-mode candidate maps after visit ``v``'s turns (when
        ``count``) and print a progress line to ``out``."""
        run = self.run
        res = solve_views(run.obs, count=True, cap=self.cap, consts={"v_display": 0}) if count else None
        run.counts.append(None if res is None else res.candidates)
        run.capped.append(res is not None and res.capped)
        if out:
            print(_progress_line(v, len(run.steps) - 1, res, result), file=out, flush=True)

    def travel(self, v: int, star, leave: int) -> bool:
        """Leave visit ``v`` along dstate ``leave`` (its heading re-read at the
        centre, :func:`aim`); False (with the stop reason) when the travel fails."""
        d = star.dstates[leave]
        heading = aim(self.here_scans, d.heading_rad)
        try:
            length, self.arrival_heading = self.agent.leave(heading, d.law)
        except ExploreError as exc:
            self.run.stopped = f"after visit {v}: {exc}"
            return False
        self.run.obs.acts.append(Act(len(self.run.steps) - 1, "travel"))
        self.left = (v, leave, length)
        return True


def _progress_line(v: int, step: int, res, result) -> str:
    """The line printed after visit ``v``: the view-mode count ``res`` (None:
    not counted) and the steering map's count of ``result``."""
    if res is None:
        n = "not counted"
    elif res.dstate_of is None:
        n = "0 (no map explains the views)"
    else:
        n = f"{res.candidates}{'+' if res.capped else ''}"
    lpm = result.candidates
    extra = "" if res is None or res.dstate_of is None else \
        f"{res.num_places} places, {res.num_dstates} dstates, "
    return (f"travel {v:3d}: step {step:3d}, {extra}candidates {n}"
            + (f" (local topology: {lpm}{'+' if result.capped else ''})" if lpm is not None else ""))
