"""Gateways: constrictions along the medial axis of free space.

Beeson et al., section 4.2 and Figure 2: the maximum of the medial-axis graph
is found and each edge is traversed looking for constrictions, where the
distance to obstacles is a local minimum near a larger maximum; a gateway is
drawn as the line from the constriction to the closest obstacles on both
sides.

Two uses:

* ``place_gateways(graph, core)``: the gateways bounding one place
  neighbourhood.  From the place's core node every edge is walked outward
  and the first constriction is taken (clearance has fallen below the
  core's and stops falling).  Each gateway is then tested: it opens a path
  fragment only when the free space beyond it goes on as a corridor of
  about the gateway's width for at least ``min_corridor_m``; doors into
  rooms (clearance widens), alcoves and cubicle openings (too short) do not.
* ``plan_gateways(graph)``: every constriction of a whole floor plan, with a
  larger maximum on *both* sides (doorways), for the floor-plan benchmark.

Grid convention (as perception.lpm): row grows with y, col with x; headings
are radians counter-clockwise from +x.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.grid_rays import (
    GridFrame,
    clearance_profile,
    path_heading,
    ray_to_obstacle,
    smooth,
    touches_unknown,
)
from perception.lawband import WIDE_LAW_WALL_M
from perception.skeleton import SkeletonGraph

#: Degrees: two gateways within either's half-width leaving less than this apart are one opening
#: (:func:`one_per_opening`).
SAME_OPENING_DEG = 40.0
#: Metres: a junction node this far from every wall or farther stands in open space (a hall:
#: the wide law band's reach, ``perception.lawband.WIDE_LAW_WALL_M``), not at a junction of
#: corridors (:func:`_constriction`).
JUNCTION_DISC_MAX_M = WIDE_LAW_WALL_M
#: Metres: two branch points are one wide junction, read through (``through_junctions``), only
#: when the medial axis between them stays this far from the walls: wider than any comfort-band
#: corridor (2.4 m, 1.2 m half-width; as ``perception.openspace.OPEN_HALF_WIDTH_M``). Two
#: junctions joined by a comfort-band corridor keep the old rule (develop random-office:4:3004
#: went wrong with the walk through them).
JUNCTION_LINK_MIN_M = 1.35


class GatewayConfig(NamedTuple):
    """Parameters of gateway finding (metres unless said otherwise).

    drop_ratio: a constriction's clearance is at most drop_ratio * the larger maximum before it
        (1.0: no drop needed, the gateway is where the core's maximal disc ends and the clearance
        stops falling; this also bounds L turns and dead ends, whose arms are as wide as the core).
    plateau_tol_m, plateau_window_m: the constriction is where clearance stops falling: within
        plateau_tol_m of the minimum over the next plateau_window_m of the edge.
    min_corridor_m: a gateway opens a path fragment only if a corridor continues this far beyond it.
    min_open_corridor_m: ... or this far and then runs into unexplored space or the LPM border.
    corridor_widen_ratio, corridor_widen_m: beyond the gateway the corridor's clearance stays below
        corridor_widen_ratio * the gateway's + corridor_widen_m; wider means a room, not a corridor.
    min_fragment_halfwidth_m: a gateway whose corridor beyond (median clearance along the edge)
        is narrower than twice this opens no path fragment: corridors are wider than doors.
    min_gateway_halfwidth_m: nor does a gateway whose own opening is narrower than twice this
        (a door, or a cubicle opening, into a room: its inside may run into unexplored space).
    tangent_m: half-length of skeleton used to estimate the direction at a gateway.
    max_gateway_dist_m: gateways are looked for no further than this from the core.
    plan_ratio, plan_window_m: floor-plan doorways need a maximum of at least plan_ratio times
        the constriction on both sides within plan_window_m.
    through_junctions: an edge from the core that reaches another junction before any
        constriction is walked on into that junction's other edges (False: the old rule, such
        an edge gives no gateway).
    min_walled_gateway_halfwidth_m: a gateway narrower than min_gateway_halfwidth_m still opens
        a fragment when at least this wide and the corridor beyond it is *seen* walled for
        min_corridor_m (not merely running into unexplored space, as a door's room may): a
        narrow corridor, not a door or an alcove (None: min_gateway_halfwidth_m, the old rule).
    """

    drop_ratio: float = 1.0
    plateau_tol_m: float = 0.06
    plateau_window_m: float = 1.0
    min_corridor_m: float = 3.0
    min_open_corridor_m: float = 0.5
    corridor_widen_ratio: float = 1.8
    min_fragment_halfwidth_m: float = 0.4
    min_gateway_halfwidth_m: float = 0.55
    corridor_widen_m: float = 0.25
    tangent_m: float = 0.6
    max_gateway_dist_m: float = 6.0
    plan_ratio: float = 1.3
    plan_window_m: float = 1.5
    through_junctions: bool = False
    min_walled_gateway_halfwidth_m: float | None = None


class Gateway(NamedTuple):
    """A gateway: constriction point, the wall-to-wall line through it and its outward direction.

    point: (x, y) metres of the constriction on the medial axis.
    ends: ((x, y), (x, y)) the line from the constriction to the nearest obstacles on both sides.
    outward_rad: heading leaving the place through the gateway (place mode; plan mode: along the edge).
    clearance_m: distance from the point to the nearest obstacle (half the opening).
    opens_fragment: the free space beyond continues as a corridor (see module docstring).
    edge: id of the skeleton edge it lies on; index: cell index along that edge, from the core.
    """

    point: tuple[float, float]
    ends: tuple[tuple[float, float], tuple[float, float]]
    outward_rad: float
    clearance_m: float
    opens_fragment: bool
    edge: int
    index: int


def _gateway_line(graph: SkeletonGraph, frame: GridFrame, rc: np.ndarray, heading: float, clearance: float):
    """The line across the opening (paper Figure 2c): from the constriction to its nearest obstacle,
    and on through the constriction to the nearest obstacle on the other side."""
    r, c = int(rc[0]), int(rc[1])
    near = np.array([graph.nearest_obstacle[0][r, c], graph.nearest_obstacle[1][r, c]])
    d = near - np.asarray(rc)
    if not d.any():
        d = np.array([math.cos(heading), -math.sin(heading)])  # degenerate: across the edge
    towards = math.atan2(float(d[0]), float(d[1]))
    reach = 3.0 * clearance / graph.resolution + 4
    other, _ = ray_to_obstacle(graph.blocked, rc, towards + math.pi, reach)
    return (frame.to_world(near), frame.to_world(other))


def first_constriction(clear: np.ndarray, arc: np.ndarray, start_max: float, config: GatewayConfig,
                       resolution: float, end_trim: int = 0, end_skip: int = 0) -> int | None:
    """Index of the first point, walking outward, where clearance has dropped and stops falling.
    The last end_trim cells (where an arm runs off the LPM and its clearance falls only because
    the grid ends) are not looked at; none of the last end_skip cells is a constriction."""
    running_max = np.maximum.accumulate(np.maximum(clear, 0.0))
    running_max = np.maximum(running_max, start_max)
    window = max(1, int(config.plateau_window_m / resolution))
    n = len(clear)
    usable = max(1, n - end_trim)
    for i in range(n - end_skip):
        if arc[i] > config.max_gateway_dist_m:
            return None
        if arc[i] < running_max[i] or clear[i] > config.drop_ratio * running_max[i]:
            continue  # still inside the maximal disc of the core, or no real drop yet
        ahead = clear[i:max(i + 1, min(usable, i + window))]
        if clear[i] <= ahead.min() + config.plateau_tol_m:
            return i
    return None


def _continuation(graph: SkeletonGraph, eid: int, from_node: int, start_index: int, gw_clear: float,
                  config: GatewayConfig) -> tuple[float, bool]:
    """How far a corridor of about the gateway's width goes on beyond it (the longest such walk
    along the skeleton, stopping where it widens into a room), and whether that walk ran into
    unexplored space or the grid border (True) rather than ending at a wall (False)."""
    limit = gw_clear * config.corridor_widen_ratio + config.corridor_widen_m

    def walk(eid: int, node: int, path: np.ndarray, visited: frozenset, so_far: float) -> tuple[float, bool]:
        clear, arc = clearance_profile(graph, path)
        too_wide = np.nonzero(clear > limit)[0]
        if len(too_wide):
            return so_far + float(arc[too_wide[0]]), False
        total = so_far + (float(arc[-1]) if len(arc) else 0.0)
        if total >= config.min_corridor_m:
            return total, False
        if touches_unknown(graph, path[-1], gw_clear):
            return total, True
        end_node = graph.other_end(eid, node)
        best = (total, False)
        for nxt in graph.incident(end_node):
            if nxt in visited:
                continue
            got = walk(nxt, end_node, graph.path_from(nxt, end_node), visited | {nxt}, total)
            if got[0] > best[0] or (got[0] == best[0] and got[1]):
                best = got
            if best[0] >= config.min_corridor_m:
                break
        return best

    return walk(eid, from_node, graph.path_from(eid, from_node)[start_index:], frozenset({eid}), 0.0)


def _ray_continuation(graph: SkeletonGraph, rc, heading: float, gw_clear: float,
                      config: GatewayConfig) -> tuple[float, bool]:
    """The same question asked straight along the gateway's outward heading through the grid:
    how far free space of about the gateway's width goes on, and whether it ran off the known map.
    Robust where the skeleton of a corridor stops short (at the LPM border, say)."""
    limit = gw_clear * config.corridor_widen_ratio + config.corridor_widen_m
    h, w = graph.free.shape
    step = graph.resolution
    t = 0.0
    while t < config.min_corridor_m:
        r = int(round(float(rc[0]) + t / step * math.sin(heading)))
        c = int(round(float(rc[1]) + t / step * math.cos(heading)))
        if not (0 <= r < h and 0 <= c < w) or graph.frontier[r, c]:
            return t, True
        if graph.blocked[r, c]:
            return t, not graph.occupied[r, c] and graph.near_frontier((r, c), gw_clear)
        if graph.clearance_m[r, c] > limit:
            return t, False
        t += step
    return t, False


def place_gateways(graph: SkeletonGraph, core: int, frame: GridFrame,
                   config: GatewayConfig = GatewayConfig()) -> list[Gateway]:
    """Gateways around the place whose core is skeleton node `core`, one per edge leaving it
    (two for a self-loop edge, one from each end), in no particular order. With
    ``config.through_junctions``, an edge that reaches another junction before any
    constriction is walked on into each of that junction's other edges (a wide junction
    whose medial axis has two branch points: the corridors leaving the second one)."""
    out: list[Gateway] = []
    seen_loops: set[int] = set()
    for eid in graph.incident(core):
        e = graph.edges[eid]
        pieces = [(eid, core, 0)]
        if e.a == e.b == core:
            paths = [e.path] if eid not in seen_loops else [e.path[::-1]]
            far = core
            seen_loops.add(eid)
        else:
            paths = [graph.path_from(eid, core)]
            far = graph.other_end(eid, core)
        for path in paths:
            walks = [(path, pieces, far)]
            clear, i = _constriction(graph, core, path, far, config)
            if i is None and far != core and graph.degree(far) == 2:
                # no constriction before a sharp-turn node: look on beyond it
                walks = [_through_turns(graph, eid, core)]
            elif i is None and _wide_junction(graph, core, far, clear, config):
                walks = _beyond_junction(graph, eid, core, path, far)
            for path_w, pieces_w, far_w in walks:
                gw = _gateway_on(graph, frame, core, path_w, pieces_w, far_w, config)
                if gw is not None:
                    out.append(gw)
    return one_per_opening(out) if config.through_junctions else out


def one_per_opening(gateways: list[Gateway]) -> list[Gateway]:
    """One gateway per opening: walks through a wide junction reach one corridor's mouth by two
    edges (round the two sides of a loop of medial axis), each with its own constriction a few
    decimetres apart; two gateways are the same opening when either's point lies within the
    other's half-width. Kept: one that opens a fragment before one that does not, then the
    narrower (the constriction proper, Beeson et al. section 4.2)."""
    kept: list[Gateway] = []
    for gw in sorted(gateways, key=lambda g: (not g.opens_fragment, g.clearance_m)):
        if not any(_same_opening(gw, k) for k in kept):
            kept.append(gw)
    return kept


def _same_opening(a: Gateway, b: Gateway) -> bool:
    """Two gateways of one corridor's mouth: within 0.5 m, or within either's half-width and
    leaving less than SAME_OPENING_DEG apart (two corridors of a junction leave at least 40
    degrees apart, sim.wildoffice.APART_DEG)."""
    d = math.dist(a.point, b.point)
    if d < 0.5:
        return True
    turn = abs(math.remainder(a.outward_rad - b.outward_rad, 2 * math.pi))
    return d < max(a.clearance_m, b.clearance_m) and turn < math.radians(SAME_OPENING_DEG)


def _constriction(graph: SkeletonGraph, core: int, path: np.ndarray, far: int,
                  config: GatewayConfig) -> tuple[np.ndarray, int | None]:
    """Clearance along ``path`` (from the core to node ``far``) and its first constriction."""
    open_arm = far != core and graph.degree(far) == 1 and graph.near_frontier(
        graph.nodes[far], graph.node_clearance(far))
    clear, arc = clearance_profile(graph, path)
    trim = int(max(float(clear[-1]), 0.5) / graph.resolution) if open_arm else 0
    skip = 0
    if _wide_junction(graph, core, far, clear, config):
        # an edge ending at another junction of corridors: its clearance falls short of that node
        # only because the edge ends there (a wide junction's second branch point), so no
        # constriction lies inside that node's own maximal disc; the walk goes on through it
        # (_beyond_junction). Not in a hall, whose medial axis branches in open space.
        skip = int(graph.node_clearance(far) / graph.resolution)
    return clear, first_constriction(clear, arc, graph.node_clearance(core), config, graph.resolution,
                                     trim, skip)


def _wide_junction(graph: SkeletonGraph, core: int, far: int, clear: np.ndarray, config: GatewayConfig) -> bool:
    """With ``through_junctions``: the edge from ``core`` to ``far`` (clearance ``clear``) joins two
    branch points of one wide junction of corridors: a link wider than any comfort-band corridor
    (JUNCTION_LINK_MIN_M) between two nodes nearer the walls than JUNCTION_DISC_MAX_M (neither in
    open space: a hall's medial axis branches there too, and a comfort-band office's halls keep
    the old rule), each with its maximal disc bounded by seen walls (:func:`_disc_seen`)."""
    return (config.through_junctions and far != core and graph.degree(far) >= 3
            and graph.node_clearance(far) < JUNCTION_DISC_MAX_M and graph.node_clearance(core) < JUNCTION_DISC_MAX_M
            and float(clear.min()) >= JUNCTION_LINK_MIN_M and _disc_seen(graph, core) and _disc_seen(graph, far))


def _disc_seen(graph: SkeletonGraph, node: int) -> bool:
    """Whether ``node``'s maximal disc (its clearance and a cell more) holds no frontier cell: its
    clearance is measured to seen walls. Unexplored space counts as wall (perception.skeleton), so
    a half-seen hall's clearance, bounded by what is not yet seen, reads below JUNCTION_DISC_MAX_M
    as a corridor junction's does: a lower bound, not a width (session 15: on develop
    random-office:6:3001 a 7 m hall seen from its corridor's mouth, 2.4 m of clearance to the
    unseen, was read through as a wide junction, and the robot stopped in it 3.8 m early)."""
    r, c = (int(round(float(v))) for v in graph.nodes[node])
    k = int(math.ceil(graph.node_clearance(node) / graph.resolution)) + 1
    rows, cols = graph.frontier.shape
    r0, r1, c0, c1 = max(0, r - k), min(rows, r + k + 1), max(0, c - k), min(cols, c + k + 1)
    yy, xx = np.ogrid[r0 - r:r1 - r, c0 - c:c1 - c]
    return not bool((graph.frontier[r0:r1, c0:c1] & (yy * yy + xx * xx <= k * k)).any())


def _beyond_junction(graph: SkeletonGraph, eid: int, core: int, path: np.ndarray, junction: int):
    """The walks from ``core`` along ``eid`` to ``junction`` and on into each other edge there
    (not back to the core): (path, pieces, far node) each, as :func:`_through_turns` gives."""
    walks = []
    for nxt in graph.incident(junction):
        if nxt == eid or graph.other_end(nxt, junction) == core:
            continue
        walks.append((np.concatenate([path, graph.path_from(nxt, junction)[1:]]),
                      [(eid, core, 0), (nxt, junction, len(path) - 1)], graph.other_end(nxt, junction)))
    return walks


def _gateway_on(graph: SkeletonGraph, frame: GridFrame, core: int, path: np.ndarray, pieces, far: int,
                config: GatewayConfig) -> Gateway | None:
    """The gateway at the first constriction of ``path`` (from the core), if any, and whether
    it opens a path fragment (see the module text)."""
    half = max(1, int(config.tangent_m / graph.resolution))
    clear, i = _constriction(graph, core, path, far, config)
    if i is None:
        return None
    # the direction of leaving: along the corridor beyond the gateway, not across the core
    ahead = path[i:min(len(path), i + 3 * half)]
    heading = path_heading(ahead, 0, len(ahead) - 1) if len(ahead) > 2 else path_heading(path, i, half)
    gw_clear = float(clear[i])
    # the edge (piece) the constriction lies on, and its index there
    eid_i, from_i, offset = max((p for p in pieces if p[2] <= i), key=lambda p: p[2])
    local = path if offset == 0 else graph.path_from(eid_i, from_i)
    length, open_end = _continuation_path(graph, eid_i, from_i, local, i - offset, gw_clear, config)
    ray_length, ray_open = _ray_continuation(graph, path[i], heading, gw_clear, config)
    if ray_length > length:
        length, open_end = ray_length, ray_open
    beyond = clear[i:i + max(2, int(config.min_corridor_m / graph.resolution))]
    opens = (float(np.median(beyond)) >= config.min_fragment_halfwidth_m
             and _wide_enough(gw_clear, length, open_end, config)
             and (length >= config.min_corridor_m or (open_end and length >= config.min_open_corridor_m)))
    return Gateway(frame.to_world(path[i]), _gateway_line(graph, frame, path[i], heading, gw_clear),
                   heading, gw_clear, bool(opens), eid_i, int(i - offset))


def _wide_enough(gw_clear: float, length: float, open_end: bool, config: GatewayConfig) -> bool:
    """Whether a gateway's opening is wide enough to open a fragment: at least
    ``min_gateway_halfwidth_m``, or ``min_walled_gateway_halfwidth_m`` with a corridor
    beyond it seen walled for ``min_corridor_m``."""
    if gw_clear >= config.min_gateway_halfwidth_m:
        return True
    walled_min = config.min_walled_gateway_halfwidth_m
    return (walled_min is not None and gw_clear >= walled_min and not open_end
            and length >= config.min_corridor_m)


def _through_turns(graph: SkeletonGraph, eid: int, core: int) -> tuple[np.ndarray, list[tuple[int, int, int]], int]:
    """The cells from ``core`` along edge ``eid``, continued through nodes of
    degree 2 (the sharp-turn nodes that perception.places.find_place_cores
    inserts into edges; a corridor's mouth can lie beyond one, in a hall whose
    skeleton bends on the way to it). Returns the path, its pieces as (edge,
    the node it is walked from, index of its first cell in the path), and the
    node where the walk ended."""
    path = graph.path_from(eid, core)
    pieces = [(eid, core, 0)]
    seen = {eid}
    node = graph.other_end(eid, core)
    while node != core and graph.degree(node) == 2:
        nxt = [x for x in graph.incident(node) if x not in seen]
        if len(nxt) != 1:
            break
        step = nxt[0]
        seen.add(step)
        pieces.append((step, node, len(path) - 1))
        path = np.concatenate([path, graph.path_from(step, node)[1:]])
        node = graph.other_end(step, node)
    return path, pieces, node


def _continuation_path(graph, eid, core, path, i, gw_clear, config):
    e = graph.edges[eid]
    if e.a == e.b:
        # a loop back to the core: the corridor beyond is this loop's own length
        clear, arc = clearance_profile(graph, path[i:])
        limit = gw_clear * config.corridor_widen_ratio + config.corridor_widen_m
        wide = np.nonzero(clear > limit)[0]
        return (float(arc[wide[0]]) if len(wide) else float(arc[-1])), False
    return _continuation(graph, eid, core, i, gw_clear, config)


def plan_gateways(graph: SkeletonGraph, frame: GridFrame, config: GatewayConfig = GatewayConfig()) -> list[Gateway]:
    """Every doorway-like constriction of a whole plan: a local minimum of clearance along an edge
    with a maximum at least plan_ratio times larger on both sides within plan_window_m."""
    half = max(1, int(config.tangent_m / graph.resolution))
    window = max(2, int(config.plan_window_m / graph.resolution))
    out: list[Gateway] = []
    for eid, e in graph.edges.items():
        path = e.path
        if len(path) < 3:
            continue
        clear, _ = clearance_profile(graph, path)
        clear = smooth(clear, 3)
        # clearance at the nodes counts as the maximum beyond each end of the edge
        start_max = graph.node_clearance(e.a)
        end_max = graph.node_clearance(e.b)
        candidates = []
        for i in range(1, len(path) - 1):
            lo, hi = max(0, i - window), min(len(path), i + window + 1)
            if clear[i] > clear[lo:hi].min() + 1e-9:
                continue
            left = max(clear[lo:i].max(), start_max if i - window <= 0 else 0.0)
            right = max(clear[i + 1:hi].max(), end_max if i + window >= len(path) - 1 else 0.0)
            if min(left, right) >= config.plan_ratio * clear[i]:
                candidates.append(i)
        # one gateway per run of neighbouring candidates: the middle of its lowest plateau
        # (a doorway through a thick wall is a stretch of equal clearance)
        runs: list[list[int]] = []
        for i in candidates:
            if runs and i - runs[-1][-1] <= window:
                runs[-1].append(i)
            else:
                runs.append([i])
        kept = []
        for run in runs:
            low = min(clear[i] for i in run)
            flat = [i for i in range(run[0], run[-1] + 1) if clear[i] <= low + 0.01]
            kept.append(flat[len(flat) // 2])
        for i in kept:
            heading = path_heading(path, i, half)
            c = float(clear[i])
            out.append(Gateway(frame.to_world(path[i]), _gateway_line(graph, frame, path[i], heading, c),
                               heading, c, True, eid, int(i)))
    return out
