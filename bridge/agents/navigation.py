"""Where to go next, read off the current preferred map only (never the world's
truth): the unexplored place dstates, the way to the nearest one, and the map
as a weighted graph for the team's bids."""
from __future__ import annotations

import math
from collections import deque

from bridge.abduce.topomap import TopoMap
from bridge.agents.auction import path_to, shortest_paths
from bridge.facts.schema import TRAVEL_LAWS, Observations

#: Why an exploration ends when it is complete.
STOP_DONE = "the preferred map has no travelable dstate without a segment"
#: Why it ends when dstates are left that no way through the map reaches.
STOP_UNREACHABLE = "the preferred map has unexplored dstates the robot cannot reach through it"
#: Why it ends when nothing travelable is left but fragments no control law
#: follows are (open space beyond a gateway): the map may be incomplete.
STOP_UNTRAVELABLE = "the preferred map has fragments no control law follows (open space), left untravelled"
#: Travels the preferred map's work may take, per segment and per unexplored
#: dstate of it: one to explore each, the rest for the ways between (a robot
#: exploring nearest-first drives each segment about twice, out and back).
TRAVELS_PER_EDGE = 3
#: Metres: the segment weight in bids before any travel was measured.
DEFAULT_SEGMENT_M = 10.0


def unexplored(topo: TopoMap) -> list[tuple[int, int]]:
    """Place nodes with a travelable control law and no segment leaving them."""
    left = {(s.place, s.dstate) for s in topo.segments}
    return [(p, d) for p in topo.places for d, law in enumerate(topo.stars[p])
            if law in TRAVEL_LAWS and (p, d) not in left]


def untravelable(topo: TopoMap) -> list[tuple[int, int]]:
    """Place dstates of fragments no control law follows either way: a dstate
    reading ``none`` whose reverse is not travelable either (a corridor wider
    than the law band, open space beyond a gateway). The inward ``none`` of a
    path ending in a hall has a travelable reverse and is not one."""
    return [(p, d) for p in topo.places for d, law in enumerate(topo.stars[p])
            if law == "none" and topo.stars[p][topo.reverses.get((p, d), d)] not in TRAVEL_LAWS]


def travel_budget(topo: TopoMap, cap: int, segment_passes: int = 1) -> int:
    """The travels an exploration may take, from what the robot knows now:
    TRAVELS_PER_EDGE for each segment and each unexplored dstate of the
    preferred map, and never more than ``cap`` (the hard budget, the caller's
    ``max_travels``, for a map that keeps growing). Why: a fixed cap is a
    budget, not a measure of the world; a size-6 office has about 40 segments
    and its exploration needs 60-80 travels, a 60-travel cap ended it early.
    ``segment_passes``: how many times each segment counts (2 for a team that
    verifies every segment by a second trace, :func:`bridge.agents.team.verification.team_budget`)."""
    work = segment_passes * len(topo.undirected_segments()) + len(unexplored(topo))
    return min(cap, TRAVELS_PER_EDGE * work)


def budget_reason(travels: int, topo: TopoMap, cap: int, segment_passes: int = 1) -> str:
    """Why the travel budget (:func:`travel_budget` with ``segment_passes``)
    ended a run (never "done": the map may be incomplete)."""
    if travels >= cap:
        return f"stopped after {travels} travels: the travel budget (the hard cap, max_travels {cap})"
    if segment_passes == 1:
        return (f"stopped after {travels} travels: the travel budget ({TRAVELS_PER_EDGE} per segment and "
                f"unexplored dstate of the preferred map)")
    return (f"stopped after {travels} travels: the team's travel budget ({TRAVELS_PER_EDGE} per segment and "
            f"unexplored dstate of the preferred map, {TRAVELS_PER_EDGE} more per segment to verify)")


def _listed(nodes: list[tuple[int, int]]) -> str:
    return ", ".join(f"({p},{d})" for p, d in nodes[:6]) + (" ..." if len(nodes) > 6 else "")


def no_departure_reason(topo: TopoMap) -> str:
    """Why :func:`next_departure` found nothing: the map is complete
    (STOP_DONE); unexplored dstates are left out of reach (STOP_UNREACHABLE,
    naming them); or fragments that no control law follows are left
    (STOP_UNTRAVELABLE, naming them): the last two the run must say rather
    than claim it is done."""
    todo = unexplored(topo)
    if todo:
        return f"{STOP_UNREACHABLE}: {_listed(todo)}"
    left = untravelable(topo)
    if left:
        return f"{STOP_UNTRAVELABLE}: {_listed(left)}"
    return STOP_DONE


def next_departure(topo: TopoMap, here: int,
                   seen: set[int] | None = None) -> tuple[int, list[int]] | None:
    """The place dstate to leave ``here`` along, towards the nearest place (in
    travels through the map) with an unexplored dstate; and the planned places.
    ``seen``: the place dstates of ``here`` the robot can leave along now (with
    misperception on, a visit judged to have missed a fragment did not see
    that dstate, so it cannot drive it); None: all. None when the map has
    nothing left to explore, or nothing the robot sees leads there."""
    todo = set(unexplored(topo))
    if not todo:
        return None

    def can_leave(p: int, d: int) -> bool:
        return p != here or seen is None or d in seen

    succ: dict[int, list[tuple[int, int]]] = {}
    for s in sorted(topo.segments):
        if can_leave(s.place, s.dstate):
            succ.setdefault(s.place, []).append((s.dstate, s.to_place))
    first: dict[int, tuple[int, list[int]] | None] = {here: None}
    queue = deque([here])
    while queue:
        p = queue.popleft()
        mine = sorted(d for q, d in todo if q == p and can_leave(p, d))
        if mine:
            if p == here:
                return mine[0], [here]
            return first[p]  # type: ignore[return-value]
        for d, q in succ.get(p, []):
            if q not in first:
                plan = first[p]
                first[q] = (d, [here, q]) if plan is None else (plan[0], plan[1] + [q])
                queue.append(q)
    return None


def seen_dstates(topo: TopoMap, visit: int) -> set[int] | None:
    """The place dstates ``visit`` saw (those it can leave along): None when it
    saw its place's whole star (no fragment judged missed)."""
    if visit not in topo.aligned:
        return None
    return set(topo.aligned[visit].values())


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


def known_segment(topo: TopoMap, place: int, dstate: int) -> bool:
    """Whether the map has a segment leaving ``place`` along ``dstate``."""
    return any(s.place == place and s.dstate == dstate for s in topo.segments)
