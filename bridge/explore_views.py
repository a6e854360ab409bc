"""``python -m bridge explore --mode views``: the classic view-based SSH
exploration in the simulator (SPEC sections 3 and 5, the seed's section 4.4).

The robot is the same as in the LPM mode (:class:`bridge.explore.SimRobotAgent`):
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
  :func:`bridge.viewgen.grid_view`. A side is open when the star has a
  travelable dstate (law midline / leftwall / rightwall) whose heading lies
  within :data:`VIEW_TOL_DEG` of ``h + 90`` (left), ``h`` (ahead) or
  ``h - 90`` degrees (right). On a grid of hallways (ACES) this gives exactly
  the views of ``bridge.viewgen.aces_world``. The view never names a place or
  a heading: it is all the classic mode sees.
* **Turns**: at every place, the last one included, the robot turns to every
  dstate in the order :func:`bridge.viewgen.plan_turns` gives (turn_right to
  the next dstate clockwise, turn_left to the previous one, turn_around to the
  reverse, with a turn_around between the two directions of each fragment),
  physically turning to each dstate's heading, and writes one ``act`` and one
  ``view`` per turn. A turn_left/turn_right whose target is the reverse of the
  dstate faced is written ``turn_around`` (it is one: V7 says a side turn ends
  on another path). A travel writes ``act(T, travel)``.
* **Steering**: the classic map has no stars to say which corridor is still
  unexplored, so the robot steers by the LPM-mode map, built in parallel from
  the same perception (:func:`bridge.online.add_visit_online`): it leaves
  along the nearest unexplored dstate (:func:`bridge.explore.next_departure`)
  and stops when that map has no travelable dstate without a segment, or
  after ``max_travels``. The LPM facts only steer (and give the comparison
  count); the facts written and scored are the view facts.
* **Re-aiming**: the odometry heading drifts while the robot turns (about a
  full circle per place), so before a travel it re-reads the star from the
  scans it took at the place centre while turning and leaves along the
  corridor of that star nearest the planned heading (:func:`aim`); without
  this the robot ran into the round atrium's wall on ACES.
* **Counting**: after each travel and the turns at the place it reached (the
  rows of the seed's table, as ``bridge.viewgen.measure``), the candidate maps
  of the view facts so far are counted with ``asp/views.lp``
  (:func:`bridge.views_abducer.solve_views`, ``v_display=0``), stopping at the
  cap.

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

import argparse
import math
import os
import sys
import time
from collections import defaultdict
from dataclasses import dataclass, field
from typing import Any, TextIO

from bridge.schema import TRAVEL_LAWS, Act, Observations, View

#: A side of a dstate's heading is open when a travelable dstate lies within
#: this many degrees of it.
VIEW_TOL_DEG = 30.0

#: Before a travel, the corridor re-read at the place centre must lie within
#: this many degrees of the planned heading (see :func:`aim`).
AIM_TOL_DEG = 35.0

#: Where the views come from: the laser star (left/ahead/right open), or the
#: panoramic camera's radial-edge view code (perception.radial.view_code).
VIEW_SOURCES = ("laser", "camera")

#: Candidate maps are counted up to this many (SPEC section 3).
DEFAULT_CAP = 100_000


def _angle_diff(a: float, b: float) -> float:
    """Absolute circular difference of two angles (radians), 0..pi."""
    return abs((a - b + math.pi) % (2 * math.pi) - math.pi)


def view_of(star, i: int, tol_deg: float = VIEW_TOL_DEG) -> str:
    """The classic view facing dstate ``i`` of a perceived star: which of
    left, ahead, right are open corridors (``l``, ``a``, ``r``), ``blocked``
    when none is."""
    h = star.dstates[i].heading_rad
    tol = math.radians(tol_deg)
    open_headings = [d.heading_rad for d in star.dstates if d.law in TRAVEL_LAWS]
    text = "".join(ch for ch, off in (("l", math.pi / 2), ("a", 0.0), ("r", -math.pi / 2))
                   if any(_angle_diff(g, h + off) <= tol for g in open_headings))
    return text or "blocked"


def view_place(star, name: str = "here"):
    """The star as a :class:`bridge.viewgen.ViewPlace`: dstates ``"0".."k-1"``
    in the star's clockwise order, their views, and the reverse partners."""
    from bridge.viewgen import ViewPlace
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
    from bridge.viewgen import plan_turns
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
    ``steering`` is the LPM-mode :class:`bridge.explore.Exploration` (its
    visits, robot and facts), used for steering and pictures only."""

    obs: Observations = field(default_factory=Observations)
    steps: list[StepRecord] = field(default_factory=list)
    counts: list[int | None] = field(default_factory=list)
    capped: list[bool] = field(default_factory=list)
    lpm_counts: list[int | None] = field(default_factory=list)
    lpm_capped: list[bool] = field(default_factory=list)
    steering: Any = None
    stopped: str = ""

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
    from perception.detector import DetectorConfig, star_from_scans
    if not scans:
        return heading
    last = scans[-1][1]
    fresh = star_from_scans(scans, (last.x, last.y), None, DetectorConfig())
    if fresh is None:
        return heading
    near = [d.heading_rad for d in fresh.dstates if d.law in TRAVEL_LAWS
            and _angle_diff(d.heading_rad, heading) <= math.radians(max_off_deg)]
    return min(near, key=lambda h: _angle_diff(h, heading)) if near else heading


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
                        views: str = "laser",
                        out: TextIO | None = sys.stdout) -> ViewsExploration:
    """Explore ``world`` the classic way: turn to every dstate at each place,
    then travel along the dstate the steering (LPM-mode) map picks; write
    view/act facts and count the view-mode candidate maps after each travel.

    ``views``: ``laser`` (:func:`view_of`: which of left, ahead, right are
    open), or ``camera``: a panorama rendered at the place centre (the
    robot's true pose there), its radial-edge view code
    (:func:`perception.radial.view_code`, rotation invariant, so every
    dstate of a visit gets the same view)."""
    if views not in VIEW_SOURCES:
        raise ValueError(f"views must be one of {', '.join(VIEW_SOURCES)}, not {views!r}")
    from bridge.abducer import IncrementalAbducer
    from bridge.explore import (Exploration, ExploreError, SimRobotAgent, VisitRecord,
                                next_departure, panorama_signature, visit_facts)
    from bridge.online import add_visit_online
    from bridge.views_abducer import solve_views
    from perception.lpm import Pose, make_scan
    from perception.radial import view_code
    from sim.camera import Camera
    from sim.control import turn_to

    agent = SimRobotAgent(world, seed)
    camera = Camera(world, seed=seed) if views == "camera" else None
    camera_view = ""
    abducer = IncrementalAbducer()
    steer = Exploration(robot=agent.robot)
    run = ViewsExploration(steering=steer)
    arriving: tuple[int, int, float] | None = None
    arrival_heading: float | None = None

    here_scans: list = []     # (Scan, Pose) taken at the place centre while turning

    def face(star, i: int, visit: int, visit_xy: tuple[float, float]) -> None:
        turn_to(agent.robot, star.dstates[i].heading_rad)
        s, o = agent.robot.scan, agent.robot.odom
        here_scans.append((make_scan(s.ranges, s.angles, s.max_range), Pose(o.x, o.y, o.theta)))
        t = len(run.steps)
        view = camera_view if camera is not None else view_of(star, i)
        run.steps.append(StepRecord(t, visit, i, view,
                                    _true_node(world, agent.robot, visit_xy)))
        run.obs.views.append(View(t, view))

    for v in range(max_travels + 1):
        star = agent.perceive(arrival_heading)
        facts = visit_facts(v, star, arriving, arrival_heading)
        if arriving is not None:
            facing = facts.travels[0].arrival
        else:
            theta = agent.robot.odom.theta
            facing = min(range(len(star.dstates)),
                         key=lambda i: (_angle_diff(star.dstates[i].heading_rad, theta), i))
        pose = agent.robot.pose
        steer.visits.append(VisitRecord(v, star, star.center, (pose.x, pose.y),
                                        len(agent.robot.trajectory) - 1, list(agent.buffer)))
        result, facts, _ = add_visit_online(abducer, facts, count=count_lpm, cap=cap, out=None)
        steer.obs.extend(facts)
        steer.add_result(result)
        run.lpm_counts.append(result.candidates)
        run.lpm_capped.append(result.capped)

        topo = result.map
        leave: int | None = None
        if topo is None:
            run.stopped = f"the steering (LPM) map explains no map at visit {v}"
        else:
            plan = next_departure(topo, topo.place_of[v])
            if plan is None:
                run.stopped = "the steering map has no travelable dstate without a segment"
            elif v == max_travels:
                run.stopped = f"stopped after {max_travels} travels"
            else:
                leave = (plan[0] - topo.rotation[v]) % len(star.dstates)

        visit_xy = (pose.x, pose.y)
        agent.goto(star.center)
        if camera is not None:
            at = agent.robot.pose
            camera_view = view_code(panorama_signature(camera, (at.x, at.y, at.theta)))
        here_scans.clear()
        face(star, facing, v, visit_xy)
        for action, nxt in turn_plan(star, facing, leave):
            run.obs.acts.append(Act(len(run.steps) - 1, action))
            face(star, nxt, v, visit_xy)

        if count:
            res = solve_views(run.obs, count=True, cap=cap, consts={"v_display": 0})
            run.counts.append(res.candidates)
            run.capped.append(res.capped)
        else:
            res = None
            run.counts.append(None)
            run.capped.append(False)
        if out:
            if res is None:
                n = "not counted"
            elif res.dstate_of is None:
                n = "0 (no map explains the views)"
            else:
                n = f"{res.candidates}{'+' if res.capped else ''}"
            lpm = result.candidates
            extra = "" if res is None or res.dstate_of is None else \
                f"{res.num_places} places, {res.num_dstates} dstates, "
            print(f"travel {v:3d}: step {len(run.steps) - 1:3d}, {extra}candidates {n}"
                  + (f" (local topology: {lpm}{'+' if result.capped else ''})"
                     if lpm is not None else ""), file=out, flush=True)
        if leave is None:
            break
        d = star.dstates[leave]
        heading = aim(here_scans, d.heading_rad)
        try:
            length, arrival_heading = agent.leave(heading, d.law)
        except ExploreError as exc:
            run.stopped = f"after visit {v}: {exc}"
            break
        run.obs.acts.append(Act(len(run.steps) - 1, "travel"))
        arriving = (v, leave, length)
    return run


# ---------------------------------------------------------------------------
# The preferred view map with its shown atoms, and map.json
# ---------------------------------------------------------------------------

@dataclass
class ViewMap:
    """The preferred classic map with the shown atoms of ``asp/views.lp``."""

    place_of: dict[int, int]
    dstate_of: dict[int, int]
    on_path: dict[int, tuple[tuple[int, int], str]]     # dstate -> (path id, pos|neg)
    segments: list[tuple[int, int, int, int]]           # observed: (P, D, Q, E)
    unique: bool
    cost: tuple[int, ...] = ()


def preferred_view_map(obs: Observations) -> ViewMap | None:
    """Solve the view facts with the display atoms on; None when no map
    explains them. ``unique``: no second optimal map."""
    import clingo

    from bridge.abducer import ASP_DIR
    ctl = clingo.Control(["--warn=none"])
    ctl.load(str(ASP_DIR / "views.lp"))
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    best: list[tuple[list[clingo.Symbol], tuple[int, ...]]] = []
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if model.optimality_proven:
                best.append((list(model.symbols(shown=True)), tuple(model.cost)))
                if len(best) >= 2:
                    break
    if not best:
        return None
    symbols, cost = best[0]
    vm = ViewMap({}, {}, {}, [], unique=len(best) == 1, cost=cost)
    for s in symbols:
        a = s.arguments
        if s.name == "place" and len(a) == 2:
            vm.place_of[a[0].number] = a[1].number
        elif s.name == "dstate_of":
            vm.dstate_of[a[0].number] = a[1].number
        elif s.name == "on_path":
            vm.on_path[a[1].number] = ((a[2].arguments[0].number, a[2].arguments[1].number),
                                       a[3].name)
        elif s.name == "segment":
            vm.segments.append(tuple(x.number for x in a))  # type: ignore[arg-type]
    vm.segments.sort()
    return vm


def consistent(obs: Observations, identification: dict[int, int]) -> bool:
    """Whether the identification (step -> first step of its dstate) is a
    candidate map of the view facts: V1-V9 hold for it."""
    import clingo

    from bridge.abducer import ASP_DIR
    ctl = clingo.Control(["--warn=none", "-c", "v_display=0"])
    ctl.load(str(ASP_DIR / "views.lp"))
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    ctl.configuration.solve.opt_mode = "ignore"
    assumptions = [(clingo.Function("v_ds", [clingo.Number(t), clingo.Number(s)]), True)
                   for t, s in sorted(identification.items())]
    return bool(ctl.solve(assumptions=assumptions).satisfiable)


def _undirected(vm: ViewMap, obs: Observations) -> list[tuple[int, int, int, int]]:
    """Each undirected segment once: travel (P,D)->(Q,E) and the travel back
    (Q, rev E)->(P, rev D) are one segment; reverses from the turn_arounds."""
    rev: dict[int, int] = {}
    for a in obs.acts:
        if a.action == "turn_around" and a.step + 1 in vm.dstate_of:
            d, e = vm.dstate_of[a.step], vm.dstate_of[a.step + 1]
            rev[d], rev[e] = e, d
    seen: set = set()
    out = []
    for p, d, q, e in vm.segments:
        key = frozenset([(p, d), (q, rev[e])]) if e in rev else (p, d, q, e)
        if key not in seen:
            seen.add(key)
            out.append((p, d, q, e))
    return out


def _path_places(vm: ViewMap, segs: list[tuple[int, int, int, int]]) -> list[dict]:
    """Paths with a segment, each with its places along its pos direction."""
    members: dict[tuple[int, int], set[int]] = defaultdict(set)
    for d, (pid, _) in vm.on_path.items():
        members[pid].add(vm.place_of[d])
    edges: dict[tuple[int, int], set[tuple[int, int]]] = defaultdict(set)
    for p, d, q, _ in segs:
        if d in vm.on_path:
            pid, sign = vm.on_path[d]
            edges[pid].add((p, q) if sign == "pos" else (q, p))
    paths = []
    for pid in sorted(edges):
        nodes = sorted(members[pid] | {x for e in edges[pid] for x in e})
        indeg = {n: 0 for n in nodes}
        for _, b in edges[pid]:
            indeg[b] += 1
        order: list[int] = []
        ready = sorted(n for n in nodes if indeg[n] == 0)
        while ready:
            n = ready.pop(0)
            order.append(n)
            for a, b in sorted(edges[pid]):
                if a == n:
                    indeg[b] -= 1
                    if indeg[b] == 0:
                        ready.append(b)
                        ready.sort()
        order += [n for n in nodes if n not in order]   # a cycle (V9 forbids it)
        paths.append({"id": list(pid), "places": order})
    return paths


def views_map_json(run: ViewsExploration, vm: ViewMap, truth=None) -> dict[str, Any]:
    """The SPEC section 6 dictionary for the preferred view map (see the
    module docstring for what each key means in this mode)."""
    views = {r.step: r.view for r in run.steps}
    visit_start = [r.step for r in run.steps if r.step == 0 or
                   run.steps[r.step - 1].visit != r.visit]
    places = []
    for p in sorted(set(vm.place_of.values())):
        ds = sorted({vm.dstate_of[t] for t, q in vm.place_of.items() if q == p})
        places.append({"id": p, "visits": [v for v in visit_start if vm.place_of.get(v) == p],
                       "star": [views[d] for d in ds]})
    segs = _undirected(vm, run.obs)
    paths = _path_places(vm, segs)
    last_count = run.counts[-1] if run.counts else None
    data: dict[str, Any] = {
        "places": places,
        "paths": paths,
        "segments": [list(s) for s in segs],
        "num_places": len(places),
        "num_paths": len(paths),
        "num_segments": len(segs),
        "unique": vm.unique,
        "candidates": last_count,
        "candidates_capped": bool(run.capped[-1]) if run.capped else False,
        "visits": len(visit_start),
        "travels": run.travels,
        "truth": None,
    }
    if truth is not None:
        ident = run.true_identification()
        same = ident is not None and ident == vm.dstate_of
        data["truth"] = {"num_places": truth.num_places, "num_paths": truth.num_paths,
                         "num_segments": truth.num_segments,
                         "correct": same and (len(places), len(paths), len(segs)) == tuple(truth)}
    return data


def run_views(args: argparse.Namespace) -> int:
    """The ``explore --mode views`` command: explore, write facts.lp,
    map.json, counts.png (both modes) and world.png; exit 0, 1 when no map
    explains the views, 2 on an input error."""
    from bridge.explore_cli import load_world_or_report, truth_counts
    from bridge.pictures import draw_counts
    from bridge.report import write_map_json
    if args.count_cap < 1:
        print(f"input error: --count-cap {args.count_cap}: must be at least 1", file=sys.stderr)
        return 2
    world = load_world_or_report(args.world)
    if world is None:
        return 2
    start = time.perf_counter()
    views = getattr(args, "views", None) or "laser"
    print(f"exploring {args.world} the classic way ({views} views, seed {args.seed}); "
          f"one line per travel, counted after the turns at the place reached:")
    run = explore_views_world(world, seed=args.seed, max_travels=args.max_travels,
                              cap=args.count_cap, views=views)
    print(f"stopped: {run.stopped} ({time.perf_counter() - start:.1f} s)")
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "facts.lp"), "w", encoding="utf-8") as handle:
        handle.write(f"% classic view facts: python -m bridge explore --world {args.world} "
                     f"--mode views --views {views} --seed {args.seed}\n")
        handle.write(run.obs.to_text())
    vm = preferred_view_map(run.obs)
    if vm is None:
        print("no map explains the views: wrote facts.lp only", file=sys.stderr)
        return 1
    truth = truth_counts(world)
    data = views_map_json(run, vm, truth)
    write_map_json(os.path.join(args.out, "map.json"), data)
    draw_counts({"views (classic)": run.counts, "local topology (LPM)": run.lpm_counts},
                os.path.join(args.out, "counts.png"),
                capped={"views (classic)": run.capped, "local topology (LPM)": run.lpm_capped},
                title=f"{args.world}: candidate maps after each travel")
    from bridge.explore_pictures import draw_world
    draw_world(world, run.steering, os.path.join(args.out, "world.png"))
    t = data["truth"]
    verdict = "" if t is None else (" = the true map" if t["correct"] else
                                    f" (truth: {t['num_places']} places, {t['num_paths']} paths, "
                                    f"{t['num_segments']} segments; not the true map)")
    more = "+ (cap reached: a lower bound)" if data["candidates_capped"] else ""
    print(f"preferred view map: {data['num_places']} places, {len(set(vm.dstate_of.values()))} "
          f"dstates, {data['num_paths']} paths, {data['num_segments']} segments{verdict}; "
          + ("unique" if data["unique"] else "NOT unique: other maps are as simple")
          + f"; {data['candidates']}{more} candidate maps")
    ident = run.true_identification()
    if ident is not None:
        print("the true map (as the robot truly faced) is "
              + ("a candidate map" if consistent(run.obs, ident) else
                 "NOT a candidate map: the views contradict it")
              + f"; true map: {len(set(ident.values()))} dstates")
    steer = run.steering.results[-1].map if run.steering.results else None
    if steer is not None:
        print(f"steering (local topology) map: {steer.num_places} places, {steer.num_paths} paths, "
              f"{steer.num_segments} segments; {run.lpm_counts[-1]} candidate maps")
    print(f"wrote {args.out}/: facts.lp map.json counts.png world.png")
    return 0
