"""Verification targets of a complete map: segments that robots of fewer than
two traces have travelled. Fewest places merges traces in unrelated frames
wherever their stars allow; only a robot of another trace travelling such a
segment can refute a wrong merge (A7 compares headings within one trace)."""
from __future__ import annotations

from bridge.abduce.topomap import TopoMap
from bridge.agents.auction import shortest_paths
from bridge.agents.navigation import budget_reason, travel_budget
from bridge.agents.team.members import TeamMember
from bridge.facts.schema import Observations

Check = tuple[int, tuple[tuple[int, int], ...], frozenset[int]]


def team_budget(topo: TopoMap, cap: int, verifying: bool) -> int:
    """The travels a team run may take, from its preferred map: the one-robot
    budget (:func:`bridge.agents.navigation.travel_budget`: TRAVELS_PER_EDGE
    per segment and unexplored dstate, never more than ``cap``), and when
    the team verifies (``verifying``: more than one robot, ``verify`` on)
    every segment counted twice. Why: a verifying team must travel every
    segment again by a robot of a second trace before it may say done, work
    the one-robot budget does not count; with it, a 3-robot team on ACES (12
    segments) was stopped at 36 travels, under the 60 it was given, while
    verifying a wrong merge its next travels would have refuted."""
    return travel_budget(topo, cap, segment_passes=2 if verifying else 1)


def team_budget_reason(travels: int, topo: TopoMap, cap: int, verifying: bool) -> str:
    """Why :func:`team_budget` ended a run (never "done")."""
    return budget_reason(travels, topo, cap, segment_passes=2 if verifying else 1)


def verification_targets(topo: TopoMap, obs: Observations, members: list[TeamMember]) -> list[Check]:
    """Segments of the map travelled (either way) by robots of fewer than two
    traces, while a robot of another trace is still going: (segment number,
    its two departure nodes, the traces that travelled it)."""
    trace = obs.trace_starts()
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
        k = node_seg.get((topo.place_of[t.visit], topo.place_dstate(t.visit, t.dstate)))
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
