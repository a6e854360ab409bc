"""map.json (SPEC section 6 keys) of a classic view-mode exploration: places
are classes of steps, paths and segments read from the shown atoms of
``asp/views.lp`` (see :mod:`bridge.agents.views` for the meaning)."""
from __future__ import annotations

from collections import defaultdict
from typing import Any, Protocol, Sequence

from bridge.abduce.views import ViewMap
from bridge.facts.schema import Observations
from bridge.report.truth import same_grouping, truth_entry


class ViewsRun(Protocol):
    """What map.json needs of a views exploration (:class:`bridge.agents.views.ViewsExploration`)."""

    steps: list
    obs: Observations
    counts: Sequence[int | None]
    capped: Sequence[bool]
    travels: int

    steering: Any                       # the steering (LPM-mode) exploration: its trace splits

    def true_identification(self) -> dict[int, int] | None: ...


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


def views_map_json(run: ViewsRun, vm: ViewMap, truth=None) -> dict[str, Any]:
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
        "trace_splits": list(run.steering.cuts) if run.steering is not None else [],
        "truth": None,
    }
    if truth is not None:
        data["truth"] = view_truth(run, vm, truth, visit_start, (len(places), len(paths), len(segs)))
    return data


def view_truth(run: ViewsRun, vm: ViewMap, truth, visit_start: list[int],
               counts: tuple[int, int, int]) -> dict[str, Any]:
    """map.json's truth in this mode: SPEC section 6's rule on the visits
    (grouped as the true places, the true counts), and, stricter, every step
    identified with the dstate the robot truly faced."""
    ident = run.true_identification()
    node = {r.step: r.true_node for r in run.steps}                  # step -> true (place, dstate)
    place_of_visit = [node[s][0] if node[s] else None for s in visit_start]
    grouped = (ident is not None and ident == vm.dstate_of
               and same_grouping([vm.place_of.get(s) for s in visit_start], place_of_visit))
    return truth_entry(counts, grouped, truth, place_of_visit)
