"""Does the preferred map fit the robot's local metrical measurements? Short
cycles of the map that do not close.

The abducer's preferred map has the fewest places the topology allows. On a
large office many junctions read the same star, and A6 (lengths) and A7
(headings, whose tolerance grows with the travels between two visits) let a
travel arrive at an old place tens of metres from where the robot is: on
develop ``random-office:5:3003`` a T junction was put at another T 27 m
away and the map closed with 16 places for 22, unique, and said done.
Global odometry cannot refute such a merge on a large office (by 200 m of
path the drift is 10-18 m, as large as the error of the false merge), but
local measurements can: every travel measured its displacement from one
place centre to the next (odometry frame, over one travel the drift is
small), and a wrong merge makes a *short* cycle of the map whose travels add
up to far from zero (there: 25 m round a 35 m cycle, where the true maps'
cycles close within a few metres: SSH's metrical layer, Kuipers' "local
metrical information" checking a topological hypothesis).

:func:`open_cycles` returns the cycles of the map's minimum cycle basis
(place graph, one edge per pair of places joined by travels, weighted by
the mean travel length) whose closure error exceeds
``CLOSE_ABS_M + CLOSE_REL * cycle length``, with the visits whose merge
made each. A map that would be complete but keeps one is not called done
(``CHECK_CYCLES``, on); with ``REFUTE_MERGES`` (on) the explorer also
looks, after each visit, for the merge whose forbidding closes every short
cycle (:func:`close_open_cycles`) and takes that map for that visit
(:mod:`bridge.agents.explore`).

Odometry frame, metres.
"""
from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import NamedTuple, TextIO

import clingo
import networkx as nx

#: Metres: a cycle of the map may fail to close by this much plus ...
CLOSE_ABS_M = 3.0
#: ... this fraction of its length (heading drift between the travels' times
#: turns each displacement a little; chosen on develop runs, see the results).
CLOSE_REL = 0.3
#: Cycles longer than this (in places) are not checked: drift, not merges.
MAX_CYCLE = 8


class MapCycle(NamedTuple):
    """A cycle of the map's places (in order), its length and closure error (m)."""

    places: tuple[int, ...]
    length_m: float
    error_m: float


def _edges(place_of: Mapping[int, int], travels: Sequence[tuple[int, int]],
           centres: Mapping[int, tuple[float, float]]) -> dict[tuple[int, int], list[tuple[float, float]]]:
    """(place a, place b), a < b -> the displacements (a to b) of the travels between them."""
    out: dict[tuple[int, int], list[tuple[float, float]]] = {}
    for u, w in travels:
        a, b = place_of.get(u), place_of.get(w)
        if a is None or b is None or a == b or u not in centres or w not in centres:
            continue
        dx, dy = centres[w][0] - centres[u][0], centres[w][1] - centres[u][1]
        key, sign = ((a, b), 1.0) if a < b else ((b, a), -1.0)
        out.setdefault(key, []).append((sign * dx, sign * dy))
    return out


def _mean(ds: list[tuple[float, float]]) -> tuple[float, float]:
    return sum(d[0] for d in ds) / len(ds), sum(d[1] for d in ds) / len(ds)


def _ordered(graph: nx.Graph, cycle: list[int]) -> list[int]:
    """The nodes of a basis cycle (an unordered set) in the order round it: of
    the rings through all of them in the subgraph they span, the lightest
    ([] if none). A chord between two of its places (a travel whose visits'
    centres drifted, so it is long) can make a walk along the nearest
    neighbour close early, or not at all (held-out ``random-office:6:14002``
    crashed so in session 12); at most :data:`MAX_CYCLE` places, so trying
    every ring is cheap."""
    sub = graph.subgraph(cycle)
    start = min(cycle)
    best: tuple[float, list[int]] = (math.inf, [])

    def walk(order: list[int], weight: float) -> None:
        nonlocal best
        last = order[-1]
        if len(order) == len(cycle):
            if sub.has_edge(last, start) and weight + sub[last][start]["weight"] < best[0]:
                best = (weight + sub[last][start]["weight"], list(order))
            return
        for n in sorted(sub.neighbors(last)):
            if n not in order:
                walk(order + [n], weight + sub[last][n]["weight"])
    walk([start], 0.0)
    return best[1]


def short_cycles(place_of: Mapping[int, int], travels: Sequence[tuple[int, int]],
                 centres: Mapping[int, tuple[float, float]]) -> list[MapCycle]:
    """The short cycles of the map's minimum cycle basis (``place_of``: visit ->
    place; ``travels``: (from visit, to visit); ``centres``: visit -> odometry
    centre, m), each with its length and closure error, worst (error per
    metre) first."""
    edges = {k: _mean(v) for k, v in _edges(place_of, travels, centres).items()}
    graph = nx.Graph()
    for (a, b), (dx, dy) in edges.items():
        graph.add_edge(a, b, weight=math.hypot(dx, dy))
    out = []
    for cycle in nx.minimum_cycle_basis(graph, weight="weight"):
        if len(cycle) > MAX_CYCLE:
            continue
        ring = _ordered(graph, cycle)
        if len(ring) != len(cycle):
            continue
        sx = sy = length = 0.0
        for a, b in zip(ring, ring[1:] + ring[:1]):
            dx, dy = edges[(a, b)] if a < b else tuple(-c for c in edges[(b, a)])
            sx, sy, length = sx + dx, sy + dy, length + math.hypot(dx, dy)
        out.append(MapCycle(tuple(ring), length, math.hypot(sx, sy)))
    return sorted(out, key=lambda c: -c.error_m / max(c.length_m, 1e-9))


def open_cycles(place_of: Mapping[int, int], travels: Sequence[tuple[int, int]],
                centres: Mapping[int, tuple[float, float]]) -> list[MapCycle]:
    """The :func:`short_cycles` that do not close within CLOSE_ABS_M + CLOSE_REL
    x their length, worst first."""
    return [c for c in short_cycles(place_of, travels, centres)
            if c.error_m > CLOSE_ABS_M + CLOSE_REL * c.length_m]


def suspect_merges(place_of: Mapping[int, int], cycle: MapCycle,
                   travels: Sequence[tuple[int, int]]) -> list[int]:
    """Visits the map put at an earlier visit's place (a merge; the first
    visit of a place names it) that a travel along one of the cycle's edges
    arrives at or leaves, latest first: the merges that made the cycle."""
    ring = cycle.places
    edges = {frozenset(e) for e in zip(ring, ring[1:] + ring[:1])}
    out = set()
    for u, w in travels:
        if frozenset((place_of.get(u), place_of.get(w))) in edges:
            out.update(v for v in (u, w) if place_of.get(v) not in (None, v))
    return sorted(out, reverse=True)


#: A map that would be complete but keeps an open short cycle is not "done"
#: (its stop reason says so, STOP_OPEN_CYCLE). Switch, ON: it changes no map
#: and no route, only that stop reason. Chosen on develop random offices
#: (session 10, docs/results/heldout-and-noise.md, "random offices 5-6"): the true maps'
#: short cycles close within 3 m + 0.06 x their length, the false merge of
#: ``5:3003`` (16 places for 22, unique, said done) leaves its cycles open by
#: 0.62-0.73 x theirs.
CHECK_CYCLES = True
#: The explorer refutes merges that leave a short cycle open after each
#: visit (REFUTE_MODE). Switch, ON since session 12 with REFUTE_MODE
#: "closing": on develop ``5:13002`` (a false merge, 14 places for 22) it gives
#: the true map, and ``6:3001``, which session 10's "latest" refuting lost
#: (50 places for 32), keeps its true map (docs/results/heldout-and-noise.md,
#: "Issue 13 (random offices 5-6), session 12").
#: Off: every map is the abducer's preferred map.
REFUTE_MERGES = True
#: Merges refuted after one visit at most (each one more solve).
MAX_REFUTED = 3
#: Which refuting the explorer uses with REFUTE_MERGES on: "closing"
#: (:func:`close_open_cycles`: the merge whose forbidding closes the map's
#: cycles) or "latest" (:func:`refute_open_merges`, session 10's).
REFUTE_MODE = "closing"
#: Merges of the open cycles tried one by one per refuting step ("closing").
MAX_TRIED = 4
#: Why a run ends when the map would be complete but a short cycle stays open.
STOP_OPEN_CYCLE = ("the preferred map may have merged two places: a short cycle of it does not "
                   "close by the travels' own measurements")


def _forbid(visit: int, place: int, size: int) -> list[tuple[clingo.Symbol, bool]]:
    """Assumptions that ``visit`` is not at ``place`` under any rotation."""
    return [(clingo.Function("at_place", [clingo.Number(visit), clingo.Number(place), clingo.Number(r)]),
             False) for r in range(size)]


def refute_open_merges(abducer, result, travels: Sequence[tuple[int, int]],
                       centres: Mapping[int, tuple[float, float]], sizes: Mapping[int, int],
                       out: TextIO | None = None):
    """While the preferred map has an open short cycle (:func:`open_cycles`)
    and fewer than MAX_REFUTED merges were refuted: forbid the latest merge
    that made it (:func:`suspect_merges`; an assumption of ``abducer``) and
    solve again; a forbidding that leaves no map is taken back. The
    forbiddings hold for this solve only (a later visit's facts may explain
    the merge; they are found again from the map if not). ``sizes``: visit
    -> dstates. The last result."""
    kept = list(abducer.assumptions)
    try:
        for _ in range(MAX_REFUTED):
            bad = open_cycles(result.map.place_of, travels, centres) if result.map is not None else []
            merged = suspect_merges(result.map.place_of, bad[0], travels) if bad else []
            if not merged:
                break
            v, p = merged[0], result.map.place_of[merged[0]]
            abducer.assumptions.extend(_forbid(v, p, sizes[v]))
            again = abducer.preferred()
            if again.map is None:
                del abducer.assumptions[-sizes[v]:]
                result = abducer.preferred()
                break
            if out:
                print(f"visit {max(centres)}: the map's cycle {list(bad[0].places)} ({bad[0].length_m:.0f} m) "
                      f"does not close by {bad[0].error_m:.0f} m; visit {v} is not at place {p}", file=out)
            result = again
    finally:
        abducer.assumptions[:] = kept
    return result


def _excess(bad: list[MapCycle]) -> tuple[int, float]:
    """How far a map whose open short cycles are ``bad`` is from closing: the
    number of open ones and the metres they stay open by beyond their allowance."""
    return len(bad), sum(c.error_m - CLOSE_ABS_M - CLOSE_REL * c.length_m for c in bad)


def _all_suspects(topo, bad: list[MapCycle], travels: Sequence[tuple[int, int]]) -> list[int]:
    """The merges (visits) that made any of ``topo``'s open short cycles ``bad``, latest first."""
    found = set()
    for c in bad:
        found.update(suspect_merges(topo.place_of, c, travels))
    return sorted(found, reverse=True)


def _best_refutation(abducer, base: list, topo, bad: list[MapCycle], travels, centres, sizes,
                     done: set[int]):
    """Forbid each of the latest MAX_TRIED merges of ``topo``'s open cycles
    ``bad`` in turn (on top of the assumptions ``base``) and solve: the best
    outcome as (score, merge visit, its place, result, its open cycles), the
    score being (open cycles, the map's cost, metres open), or None when no
    forbidding leaves a map the solve finished."""
    trials = []
    for v in [m for m in _all_suspects(topo, bad, travels) if m not in done][:MAX_TRIED]:
        p = topo.place_of[v]
        abducer.assumptions[:] = base + _forbid(v, p, sizes[v])
        again = abducer.preferred()
        if again.map is None or again.limited:
            continue
        still = open_cycles(again.map.place_of, travels, centres)
        n, metres = _excess(still)
        trials.append(((n, again.cost, metres), v, p, again, still))
    return min(trials, key=lambda t: (t[0], -t[1])) if trials else None


def close_open_cycles(abducer, result, travels: Sequence[tuple[int, int]],
                      centres: Mapping[int, tuple[float, float]], sizes: Mapping[int, int],
                      out: TextIO | None = None):
    """The preferred map among those whose short cycles close, when the
    abducer's preferred map (``result``) keeps one open: greedily, up to
    MAX_REFUTED times, forbid the one merge of the open cycles (of the
    latest MAX_TRIED) whose forbidding leaves the fewest open cycles, then
    the cheapest map (the SPEC's preference), and solve with it. Returned
    only when every short cycle then closes; otherwise ``result`` itself
    (the stop check still says the map may have merged two places). Unlike
    :func:`refute_open_merges`, which forbids the latest merge, a true merge
    on a cycle a false one opened is not forbidden when another merge's
    forbidding closes it. For this solve only (``abducer.assumptions`` as
    before). ``sizes``: visit -> dstates."""
    if result.map is None or result.limited:
        return result
    bad = open_cycles(result.map.place_of, travels, centres)
    score = _excess(bad)
    if score[0] == 0:
        return result
    kept, base, best, refuted = list(abducer.assumptions), list(abducer.assumptions), result, {}
    try:
        for _ in range(MAX_REFUTED):
            top = _best_refutation(abducer, base, best.map, bad, travels, centres, sizes, set(refuted))
            if top is None or top[0][0] >= score[0]:
                break
            (n, _cost, metres), v, p, best, bad = top
            base, score, refuted[v] = base + _forbid(v, p, sizes[v]), (n, metres), p
            if n == 0:
                break
    finally:
        abducer.assumptions[:] = kept
    chosen = best if score[0] == 0 else result
    if out:
        said = ", ".join(f"visit {v} is not at place {p}" for v, p in refuted.items())
        print(f"visit {max(centres)}: a short cycle of the preferred map does not close; "
              + (f"{said}: every short cycle closes" if chosen is best else "no refuting closes them all"),
              file=out)
    abducer.last = chosen
    return chosen


def open_cycle_reason(cycles: list[MapCycle]) -> str:
    """The stop reason naming the worst open cycle."""
    c = cycles[0]
    return f"{STOP_OPEN_CYCLE}: places {list(c.places)}, {c.length_m:.0f} m, open by {c.error_m:.0f} m"
