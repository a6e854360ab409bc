"""Market-based allocation of exploration targets among robots, and team coverage metrics.

After paper 001 (Shi & Hong), sec. 4 "Cooperative exploration": robots
share a topological map and the exploration targets (nodes with an
unexplored opening; here, untravelled corridors) are allocated by auction.
Each robot bids its travel cost to each target, the shortest path length
over the known map; the lowest bid wins. :func:`sequential_auction` is a
sequential single-item auction: in each round every robot still without a
target bids on every target still free, the lowest bid of all wins, the
winner and its target leave the round, until robots or targets run out (so
each robot wins at most one target). Ties go to the robot given first, then
to the target given first: the allocation is deterministic.

:func:`explore_graph` runs a team over a pure graph world (places and
corridors with lengths, e.g. :func:`bridge.synthetic.acesgrid.aces_grid` or
:func:`bridge.synthetic.gridoffice.office`), unit speed, until every corridor has been
travelled, and reports the seed's two figures (paper 001, sec. 4, Fig. 7):
the time spent, and the repeat coverage rate, which the paper defines as
``100 * (N_visit - N_total) / N_total`` with N_visit "the total number of
visited times for all the nodes" and N_total "the sum of the nodes in the
environment" (:func:`repeat_coverage_rate`). The same formula over corridors
(travels against corridors) is reported alongside, as issue 6 counts
segments.

Graphs are plain adjacency dicts ``{node: {neighbour: length}}`` (lengths in
metres, >= 0; give both directions for an undirected map), so nothing here
depends on the map-building modules.
"""
from __future__ import annotations

import heapq
import math
from typing import Hashable, Iterable, Mapping, NamedTuple, Protocol, Sequence

Node = Hashable
Graph = Mapping[Node, Mapping[Node, float]]
#: Costs closer than this (metres) are a tie, settled by the given order.
COST_TIE = 1e-9


# ------------------------------------------------------------ shortest paths
def graph_from_edges(edges: Iterable[tuple[Node, Node, float]]) -> dict[Node, dict[Node, float]]:
    """An undirected adjacency dict from (a, b, length) edges (the shorter of repeated edges)."""
    graph: dict[Node, dict[Node, float]] = {}
    for a, b, length in edges:
        if not length >= 0.0:
            raise ValueError(f"edge ({a!r}, {b!r}) has length {length}; lengths must be >= 0 metres")
        for u, v in ((a, b), (b, a)):
            row = graph.setdefault(u, {})
            row[v] = min(float(length), row.get(v, math.inf))
    return graph


def shortest_paths(graph: Graph, source: Node) -> tuple[dict[Node, float], dict[Node, Node]]:
    """Dijkstra from ``source``: metres to every reachable node, and each node's predecessor.

    Nodes are settled in order of distance, ties in the order they were
    first reached, so predecessors are deterministic.
    """
    dist: dict[Node, float] = {source: 0.0}
    prev: dict[Node, Node] = {}
    order = 0
    heap: list[tuple[float, int, Node]] = [(0.0, order, source)]
    done: set[Node] = set()
    while heap:
        d, _, u = heapq.heappop(heap)
        if u in done:
            continue
        done.add(u)
        for v, length in graph.get(u, {}).items():
            if length < 0.0:
                raise ValueError(f"edge ({u!r}, {v!r}) has negative length {length}")
            nd = d + length
            if nd < dist.get(v, math.inf) - COST_TIE:
                dist[v], prev[v] = nd, u
                order += 1
                heapq.heappush(heap, (nd, order, v))
    return dist, prev


def path_to(prev: Mapping[Node, Node], source: Node, target: Node) -> list[Node]:
    """Nodes from ``source`` to ``target`` along the predecessors of :func:`shortest_paths`."""
    path = [target]
    while path[-1] != source:
        if path[-1] not in prev:
            raise ValueError(f"{target!r} is not reachable from {source!r}")
        path.append(prev[path[-1]])
    return path[::-1]


# ------------------------------------------------------------------ auction
class Target(NamedTuple):
    """An exploration target: reached at any of its entry nodes, then ``extra`` metres more.

    entries: (node, extra) pairs; a robot's cost is the least of
        distance(robot, node) + extra (e.g. the two ends of an untravelled
        corridor, each with the corridor's length to travel it).
    """

    name: Hashable
    entries: tuple[tuple[Node, float], ...]


def node_target(node: Node) -> Target:
    """A target that is one node of the graph (the paper's commodities)."""
    return Target(node, ((node, 0.0),))


class Award(NamedTuple):
    """A won target: robot, target name, its winning bid (metres), the entry node it goes to."""

    robot: Hashable
    target: Hashable
    cost: float
    entry: Node


def bid(dist: Mapping[Node, float], target: Target) -> tuple[float, Node | None]:
    """A robot's bid on a target given its distances: (cost, entry); (inf, None) if unreachable.
    Equal costs go to the entry given first."""
    best: tuple[float, Node | None] = (math.inf, None)
    for node, extra in target.entries:
        cost = dist.get(node, math.inf) + extra
        if cost < best[0] - COST_TIE:
            best = (cost, node)
    return best


def sequential_auction(graph: Graph, robots: Mapping[Hashable, Node],
                       targets: Sequence[Target | Node]) -> list[Award]:
    """Sequential single-item auction of ``targets`` among ``robots`` (name -> node).

    Every round the lowest bid of all remaining robots on all remaining
    targets wins; ties go to the robot listed first, then the target listed
    first. Unreachable targets get no bid. Returns the awards in the order
    they were won.
    """
    targets = [t if isinstance(t, Target) else node_target(t) for t in targets]
    names = [t.name for t in targets]
    if len(set(names)) != len(names):
        raise ValueError(f"target names must be distinct, got {names}")
    for robot, node in robots.items():
        if node not in graph and not any(node in row for row in graph.values()):
            raise ValueError(f"robot {robot!r} is at {node!r}, which is not a node of the graph")
    table: list[tuple[float, int, int, float, Node]] = []  # (rounded cost, robot rank, target rank, cost, entry)
    robot_names = list(robots)
    for r, robot in enumerate(robot_names):
        dist, _ = shortest_paths(graph, robots[robot])
        for t, target in enumerate(targets):
            cost, entry = bid(dist, target)
            if math.isfinite(cost):
                table.append((round(cost, 9), r, t, cost, entry))
    table.sort(key=lambda row: row[:3])
    awards: list[Award] = []
    robots_done: set[int] = set()
    targets_done: set[int] = set()
    for _, r, t, cost, entry in table:  # the cheapest remaining bid of a free pair wins
        if r in robots_done or t in targets_done:
            continue
        awards.append(Award(robot_names[r], names[t], cost, entry))
        robots_done.add(r)
        targets_done.add(t)
    return awards


# ---------------------------------------------------------------- metrics
def repeat_coverage_rate(visits: int, total: int) -> float:
    """Repeat coverage rate, percent (paper 001, sec. 4, Fig. 7b):
    ``100 * (N_visit - N_total) / N_total``, N_visit the number of visits to all
    nodes together, N_total the number of nodes. 0 when every node was visited
    exactly once."""
    if total <= 0:
        raise ValueError(f"the number of nodes must be positive, got {total}")
    if visits < 0:
        raise ValueError(f"the number of visits cannot be negative, got {visits}")
    return 100.0 * (visits - total) / total


# -------------------------------------------------------- team simulation
class CorridorLike(Protocol):
    a: int
    b: int
    length: float


class WorldLike(Protocol):
    """What :func:`explore_graph` needs of a world (a GraphWorld has it)."""

    places: Sequence[object]
    corridors: Sequence[CorridorLike]


class TeamRun(NamedTuple):
    """A team's coverage of a graph world.

    time: seconds at 1 m/s (metres) until the last corridor was travelled.
    travels: corridor traversals by all robots.
    visits: N_visit: arrivals at places, each robot's start included.
    places, corridors: N_total of places and of corridors.
    node_repeat_rate: the paper's repeat coverage rate over places, percent.
    segment_repeat_rate: the same formula over corridors (travels), percent.
    routes: the places each robot went through, start first.
    auctions: auctions held.
    """

    time: float
    travels: int
    visits: int
    places: int
    corridors: int
    node_repeat_rate: float
    segment_repeat_rate: float
    routes: tuple[tuple[int, ...], ...]
    auctions: int


class _Robot:
    """A robot's plan: legs (corridor, from, to) still to go, and when the current leg ends."""

    def __init__(self, place: int) -> None:
        self.place = place
        self.legs: list[tuple[int, int, int]] = []
        self.arrival = math.inf
        self.target: int | None = None
        self.route = [place]


def explore_graph(world: WorldLike, starts: Sequence[int]) -> TeamRun:
    """Cover every corridor of ``world`` with one robot per start place (unit speed).

    The robots share one map (paper 001 merges their maps by recognising
    nodes; here the merge is taken as given): the corridors travelled so far,
    and the untravelled corridors leaving visited places, the targets.
    Whenever robots are idle (at the start, and after each arrival that ends
    a robot's plan) the idle robots auction the free targets
    (:func:`sequential_auction`, bid = known shortest path to an end of the
    corridor plus its length); a winner goes there along travelled
    corridors and travels the target. Robots that win nothing wait for the
    next auction. Arrivals at the same moment are handled in robot order.
    """
    n_places, corridors = len(world.places), list(world.corridors)
    if not starts:
        raise ValueError("need at least one robot (one start place)")
    for s in starts:
        if not 0 <= s < n_places:
            raise ValueError(f"start place {s} does not exist (places 0..{n_places - 1})")
    robots = [_Robot(int(s)) for s in starts]
    travelled = [0] * len(corridors)
    visits = [0] * n_places
    for r in robots:
        visits[r.place] += 1
    known: dict[int, dict[int, float]] = {p: {} for p in range(n_places)}
    between = _corridor_index(corridors, n_places)
    now, auctions, uncovered = 0.0, 0, len(corridors)
    while uncovered:
        auctions += _auction_idle(robots, corridors, travelled, visits, known, between, now)
        moving = [r for r in robots if r.legs]
        if not moving:
            raise ValueError(f"{uncovered} corridors cannot be reached from the start places "
                             f"{list(starts)} (is the world connected?)")
        now = min(r.arrival for r in moving)
        for r in robots:  # robot order settles simultaneous arrivals
            if r.legs and r.arrival <= now + COST_TIE:
                uncovered -= _arrive(r, corridors, travelled, visits, known, now)
    total_travels = sum(travelled)
    return TeamRun(now, total_travels, sum(visits), n_places, len(corridors),
                   repeat_coverage_rate(sum(visits), n_places),
                   repeat_coverage_rate(total_travels, len(corridors)) if corridors else 0.0,
                   tuple(tuple(r.route) for r in robots), auctions)


def _corridor_index(corridors: Sequence[CorridorLike], n_places: int) -> dict[frozenset[int], int]:
    """{a, b} -> corridor index, after checking ends, lengths and that no pair repeats."""
    index: dict[frozenset[int], int] = {}
    for i, c in enumerate(corridors):
        if not (0 <= c.a < n_places and 0 <= c.b < n_places) or c.a == c.b:
            raise ValueError(f"corridor {i} ({c.a}, {c.b}): ends must be two different places 0..{n_places - 1}")
        if not float(c.length) > 0.0:
            raise ValueError(f"corridor {i} ({c.a}, {c.b}): length must be positive, got {c.length}")
        key = frozenset((c.a, c.b))
        if key in index:
            raise ValueError(f"corridor {i} ({c.a}, {c.b}): a second corridor between the same places")
        index[key] = i
    return index


def _arrive(robot: _Robot, corridors: Sequence[CorridorLike], travelled: list[int], visits: list[int],
            known: dict[int, dict[int, float]], now: float) -> int:
    """Finish the robot's current leg at time ``now``; start its next one. Returns 1 when
    the leg covered a corridor for the first time, else 0."""
    corridor, _, to = robot.legs.pop(0)
    first_time = travelled[corridor] == 0
    travelled[corridor] += 1
    c = corridors[corridor]
    known[c.a][c.b] = known[c.b][c.a] = float(c.length)
    visits[to] += 1
    robot.place = to
    robot.route.append(to)
    if robot.legs:
        robot.arrival = now + float(corridors[robot.legs[0][0]].length)
    else:
        robot.arrival, robot.target = math.inf, None
    return 1 if first_time else 0


def _auction_idle(robots: list[_Robot], corridors: Sequence[CorridorLike], travelled: list[int],
                  visits: list[int], known: dict[int, dict[int, float]],
                  between: Mapping[frozenset[int], int], now: float) -> int:
    """Auction the free targets among the idle robots and set the winners going.
    Returns 1 if an auction was held, else 0."""
    idle = {k: r.place for k, r in enumerate(robots) if not r.legs}
    taken = {r.target for r in robots if r.target is not None}
    targets = _free_targets(corridors, travelled, visits, taken)
    if not idle or not targets:
        return 0
    for award in sequential_auction(known, idle, targets):
        robot = robots[award.robot]
        _, prev = shortest_paths(known, robot.place)
        way = path_to(prev, robot.place, award.entry)
        c = corridors[award.target]
        far_end = c.b if award.entry == c.a else c.a
        robot.legs = [(between[frozenset((u, v))], u, v) for u, v in zip(way, way[1:])]
        robot.legs.append((award.target, award.entry, far_end))
        robot.target = award.target
        robot.arrival = now + float(corridors[robot.legs[0][0]].length)
    return 1


def _free_targets(corridors: Sequence[CorridorLike], travelled: list[int], visits: list[int],
                  taken: set[int]) -> list[Target]:
    """Untravelled corridors leaving a visited place, not already someone's target, in
    corridor order; each is entered at a visited end."""
    out = []
    for i, c in enumerate(corridors):
        if travelled[i] or i in taken:
            continue
        entries = tuple((p, float(c.length)) for p in (c.a, c.b) if visits[p])
        if entries:
            out.append(Target(i, entries))
    return out


def dispersed_starts(world: WorldLike, robots: int, first: int = 0) -> list[int]:
    """Start places spread over the world: ``first``, then again and again the place
    farthest (by corridor length) from those chosen, ties to the lowest index."""
    if robots < 1 or robots > len(world.places):
        raise ValueError(f"robots must be in 1..{len(world.places)}, got {robots}")
    graph = graph_from_edges((c.a, c.b, c.length) for c in world.corridors)
    return farthest_first(graph, len(world.places), first, robots)


def farthest_first(graph: dict, n: int, first: int, count: int) -> list[int]:
    """``count`` of the places 0..n-1 of ``graph`` (:func:`graph_from_edges`):
    ``first``, then again and again the place farthest (shortest path) from
    those chosen, ties to the lowest index (one unreachable counts as farthest)."""
    chosen = [first]
    nearest = dict(shortest_paths(graph, first)[0])
    while len(chosen) < count:
        candidates = [p for p in range(n) if p not in chosen]
        far = max(candidates, key=lambda p: (nearest.get(p, math.inf), -p))
        chosen.append(far)
        for p, d in shortest_paths(graph, far)[0].items():
            nearest[p] = min(nearest.get(p, math.inf), d)
    return chosen
