"""Benchmark offices for the abducer (issue 2, "Speed"): jittered grids of
hallways explored by a frontier strategy.

:func:`office` draws an N x N grid of places (spacing :data:`SPACING_M`, each
place jittered), removes some corridors while keeping the floor connected,
adds dead-end spurs outward from boundary places, gives a third of the
corridor ends a wall-following control law, and explores the floor from
place 0: travel an untravelled corridor of the current place if it has one,
else go by the shortest known way (through travelled corridors, by length)
to the nearest place with one. The run stops when every corridor has been
travelled, so the true map is fully observed. Facts come from
:func:`bridge.synthetic.graphrun.simulate` (headings drift by a Gaussian random walk
of 3 degrees per travel by default).

Everything is drawn from ``numpy.random.default_rng(seed)``: the same
``(n, seed)`` gives the same world and route.
"""
from __future__ import annotations

import heapq
import math

import numpy as np

from bridge.synthetic.graphworld import Corridor, GraphWorld, Place, corridor

#: Grid spacing, metres.
SPACING_M = 10.0
#: Each place is moved by up to this much in x and y, metres. Small enough that
#: opposite corridors of a row still pair into one path (within 30 degrees).
JITTER_M = 1.0
#: Fraction of the grid's corridors removed (as far as connectivity allows).
REMOVE_FRACTION = 0.22
#: Fraction of corridor ends with a ``leftwall``/``rightwall`` control law.
WALL_LAW_FRACTION = 1.0 / 3.0


def office(n: int, seed: int, *, remove_fraction: float = REMOVE_FRACTION,
           spurs: int | None = None, start: int = 0) -> tuple[GraphWorld, list[int]]:
    """An ``n`` x ``n`` office and its frontier exploration route from ``start``.

    ``spurs`` dead-end spurs (default ``n - 1``) leave distinct boundary places
    outward. Returns the world and the list of places visited in order.
    """
    if n < 2:
        raise ValueError(f"an office needs n >= 2, got {n}")
    if not 0 <= remove_fraction < 1:
        raise ValueError(f"remove_fraction must be in [0, 1), got {remove_fraction}")
    rng = np.random.default_rng(seed)
    places = [Place(col * SPACING_M + float(rng.uniform(-JITTER_M, JITTER_M)),
                    row * SPACING_M + float(rng.uniform(-JITTER_M, JITTER_M)))
              for row in range(n) for col in range(n)]
    edges = [(r * n + c, r * n + c + 1) for r in range(n) for c in range(n - 1)]
    edges += [(r * n + c, (r + 1) * n + c) for r in range(n - 1) for c in range(n)]
    edges = _remove_keeping_connected(edges, len(places), int(round(remove_fraction * len(edges))), rng)
    edges += _add_spurs(places, n, n - 1 if spurs is None else spurs, rng)
    corridors = _assign_laws([corridor(places, a, b) for a, b in edges], rng)
    world = GraphWorld(tuple(places), tuple(corridors), name=f"office{n}x{n}-seed{seed}")
    if not 0 <= start < len(world.places):
        raise ValueError(f"start place {start} does not exist")
    return world, frontier_route(world, start)


def _remove_keeping_connected(edges: list[tuple[int, int]], count: int, target: int,
                              rng: np.random.Generator) -> list[tuple[int, int]]:
    """Remove up to ``target`` edges in random order, skipping any whose removal disconnects."""
    kept = list(edges)
    removed = 0
    for k in rng.permutation(len(edges)):
        if removed == target:
            break
        trial = [e for e in kept if e != edges[k]]
        if _connected(trial, count):
            kept, removed = trial, removed + 1
    return kept


def _connected(edges: list[tuple[int, int]], count: int) -> bool:
    """Whether the edges join all ``count`` places."""
    nbrs: list[list[int]] = [[] for _ in range(count)]
    for a, b in edges:
        nbrs[a].append(b)
        nbrs[b].append(a)
    seen, todo = {0}, [0]
    while todo:
        for q in nbrs[todo.pop()]:
            if q not in seen:
                seen.add(q)
                todo.append(q)
    return len(seen) == count


def _add_spurs(places: list[Place], n: int, count: int, rng: np.random.Generator) -> list[tuple[int, int]]:
    """Append ``count`` dead-end places outward of distinct boundary places; their corridors."""
    boundary: list[tuple[int, float, float]] = []  # (place, outward dx, dy)
    for c in range(n):
        boundary += [(c, 0.0, -1.0), ((n - 1) * n + c, 0.0, 1.0)]
    for r in range(1, n - 1):
        boundary += [(r * n, -1.0, 0.0), (r * n + n - 1, 1.0, 0.0)]
    if count > len(boundary):
        raise ValueError(f"at most {len(boundary)} spurs fit an {n}x{n} office, asked for {count}")
    out: list[tuple[int, int]] = []
    for k in sorted(rng.choice(len(boundary), size=count, replace=False)):
        p, dx, dy = boundary[int(k)]
        reach = SPACING_M * float(rng.uniform(0.35, 0.6))
        side = float(rng.uniform(-JITTER_M, JITTER_M))
        places.append(Place(places[p].x + dx * reach + dy * side, places[p].y + dy * reach + dx * side))
        out.append((p, len(places) - 1))
    return out


def _assign_laws(corridors: list[Corridor], rng: np.random.Generator) -> list[Corridor]:
    """Give a random third of the corridor ends ``leftwall`` or ``rightwall``."""
    ends = 2 * len(corridors)
    chosen = rng.choice(ends, size=int(round(WALL_LAW_FRACTION * ends)), replace=False)
    laws = {int(e): ("leftwall", "rightwall")[int(rng.integers(2))] for e in sorted(chosen)}
    return [c._replace(law_a=laws.get(2 * i, "midline"), law_b=laws.get(2 * i + 1, "midline"))
            for i, c in enumerate(corridors)]


def frontier_route(world: GraphWorld, start: int = 0) -> list[int]:
    """Explore until every corridor is travelled; the places visited in order.

    At a place with untravelled corridors, travel the one with the smallest
    corridor index; otherwise follow the shortest path (by length, through
    travelled corridors only: the robot knows nothing else) to the nearest
    place that has one.
    """
    incident: list[list[int]] = [[] for _ in world.places]
    for i, c in enumerate(world.corridors):
        incident[c.a].append(i)
        incident[c.b].append(i)
    travelled: set[int] = set()
    route = [start]

    def other(i: int, p: int) -> int:
        c = world.corridors[i]
        return c.b if c.a == p else c.a

    while len(travelled) < len(world.corridors):
        here = route[-1]
        fresh = [i for i in incident[here] if i not in travelled]
        if fresh:
            travelled.add(fresh[0])
            route.append(other(fresh[0], here))
            continue
        dist, back = {here: 0.0}, {here: -1}
        heap = [(0.0, here)]
        goal = -1
        while heap:
            d, p = heapq.heappop(heap)
            if d > dist[p]:
                continue
            if any(i not in travelled for i in incident[p]):
                goal = p
                break
            for i in incident[p]:
                if i not in travelled:
                    continue
                q = other(i, p)
                nd = d + world.corridors[i].length
                if nd < dist.get(q, math.inf) - 1e-12:
                    dist[q], back[q] = nd, p
                    heapq.heappush(heap, (nd, q))
        if goal < 0:
            raise ValueError(f"world {world.name!r}: untravelled corridors cannot be reached")
        way = [goal]
        while back[way[-1]] != here:
            way.append(back[way[-1]])
        route.extend(reversed(way))
    return route
