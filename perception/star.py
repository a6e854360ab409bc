"""Path fragments and the small-scale star of a place neighbourhood.

Beeson et al., sections 4.2-4.3.  Each gateway that opens a path fragment
belongs to exactly one fragment.  Whether two gateways share a fragment (the
path continues through the place) is decided as the paper's footnote 4 says:
the inward-facing gateway is projected across the LPM until it meets a
gateway on the other side (continues), an obstacle (terminates: ``deadend``)
or runs too far from any obstacle to support a control law (terminates:
``none``).

The star is the clockwise circular order of directed path fragments
(dstates).  A fragment through the place gives two dstates (leaving through
either gateway); a fragment ending here gives its outward dstate and its
inward one, whose heading is the projection direction, so it takes its place
in the clockwise order by that projection.  Clockwise means headings
decrease; the star is numbered from the dstate nearest the robot's arrival
heading.

Control law for leaving along a dstate (the rule shared with the simulator):
``midline`` when walls lie within ``law_wall_m`` of the fragment's axis on
both sides, ``leftwall`` / ``rightwall`` when only on that side and the
other side has no wall within ``law_open_m`` (else ``midline``: a corridor
of borderline width), ``none`` when on neither; ``deadend`` for an inward
dstate whose projection is blocked.

Headings are radians, counter-clockwise, in the LPM's (odometry) frame.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.angles import TAU, angle_diff, wrap_angle
from perception.gateways import Gateway, GatewayConfig, place_gateways
from perception.grid_rays import GridFrame, ray_to_obstacle
from perception.lawband import LAW_OPEN_M, LAW_WALL_M
from perception.lpm import LocalPerceptualModel
from perception.places import PlaceCoreConfig, find_place_cores
from perception.skeleton import SkeletonConfig, SkeletonGraph, build_skeleton_graph

MIDLINE, LEFTWALL, RIGHTWALL, DEADEND, NONE = "midline", "leftwall", "rightwall", "deadend", "none"
TRAVELABLE = (MIDLINE, LEFTWALL, RIGHTWALL)


class StarConfig(NamedTuple):
    """law_wall_m: a wall this close to the fragment axis supports a wall-following law (metres).
    law_sample_m: the stretch beyond a gateway whose walls decide its law (metres).
    law_search_m: how far beyond the gateway the first wall beside the axis is looked for.
    law_open_m: a side is open (for leftwall/rightwall on the other) only with no wall this close.
    pair_angle_deg: two gateways can share a fragment when their outward headings are at least
        180 - pair_angle_deg apart.
    pair_margin_m: the projected line may pass this far beyond a gateway's end and still meet it.
    wide_band_m: (law_wall_m, law_open_m) of a wider band, asked only where the band above finds
        no wall on either side (``none``): a corridor wider than the band is named by the wide one,
        every fragment the band above names keeps its law (None: no wider band).
    wide_walls_midline: with ``wide_band_m``, a ``leftwall`` / ``rightwall`` of the band above that
        the wide band names ``midline`` (the other wall within the wide band) is ``midline``.
    wide_min_halfwidth_m: the wide band is asked (laws and inward projections) only for a gateway at
        least this wide (half-width, metres): a wide corridor's mouth, not a comfort-band corridor's
        nor a door (0: every gateway)."""

    law_wall_m: float = LAW_WALL_M
    law_open_m: float = LAW_OPEN_M
    law_sample_m: tuple[float, float] = (0.3, 1.5)
    law_search_m: float = 3.0
    pair_angle_deg: float = 45.0
    pair_margin_m: float = 0.3
    wide_band_m: tuple[float, float] | None = None
    wide_walls_midline: bool = False
    wide_min_halfwidth_m: float = 0.0


class StarDstate(NamedTuple):
    """One directed path fragment.

    heading_rad: direction of leaving (or, for an inward dstate, of the projection), odometry frame.
    law: midline | leftwall | rightwall | deadend | none.
    reverse_index: index of the other direction of the same fragment.
    gateway: the gateway this dstate leaves through (outward), or enters through (inward).
    outward: True when leaving through the gateway, False for the inward dstate of a terminating fragment.
    fragment: index of the path fragment (0..).
    """

    heading_rad: float
    law: str
    reverse_index: int
    gateway: Gateway
    outward: bool
    fragment: int


class Star(NamedTuple):
    """The small-scale star: dstates in clockwise order, numbered from the arrival heading."""

    dstates: tuple[StarDstate, ...]
    center: tuple[float, float]
    gateways: tuple[Gateway, ...]  # all gateways found, including those that open no fragment
    core_clearance_m: float = 0.0  # metres from the core to the nearest obstacle (0: not known)

    @property
    def laws(self) -> tuple[str, ...]:
        return tuple(d.law for d in self.dstates)

    @property
    def num_fragments(self) -> int:
        return len({d.fragment for d in self.dstates})

    def is_plain_corridor(self) -> bool:
        """One fragment running straight through: a stretch of path, not a place."""
        return len(self.dstates) == 2 and all(d.outward for d in self.dstates)

    def is_place(self) -> bool:
        """Not a plain corridor, and not a lone fragment that merely runs into unexplored space
        (a dead end needs a wall that was seen)."""
        if not self.dstates or self.is_plain_corridor():
            return False
        if len(self.dstates) == 2 and any(d.law == NONE and not d.outward for d in self.dstates):
            return False
        return True

    def is_open_place(self, ratio: float) -> bool:
        """A path running straight through open space: one fragment through (a plain corridor
        by :meth:`is_plain_corridor`) whose core is at least ``ratio`` times as far from the walls
        as its gateways are (a hall the corridor crosses: the gateways at its mouths bound a
        place neighbourhood). ``ratio`` 0 or less: never."""
        if ratio <= 0 or not self.is_plain_corridor():
            return False
        widest = max(d.gateway.clearance_m for d in self.dstates)
        return self.core_clearance_m >= ratio * widest

    def ends_in_open_space(self) -> bool:
        """A lone fragment whose inward dstate reads ``none``: the path ends in open space (a hall
        entered from one corridor). :meth:`is_place` says no (it may also be a corridor running
        into space not yet seen); a robot whose control law ended at a wall there knows better."""
        if len(self.dstates) != 2:
            return False
        inward = [d for d in self.dstates if not d.outward]
        outward = [d for d in self.dstates if d.outward]
        return (len(inward) == 1 and inward[0].law == NONE and len(outward) == 1
                and outward[0].law in TRAVELABLE)


def _wall_within(occupied: np.ndarray, frame: GridFrame, xy, heading: float, reach_m: float) -> bool:
    rc = frame.to_cell(xy)
    _, hit = ray_to_obstacle(occupied, rc, heading, reach_m / frame.resolution)
    return hit


def control_law(occupied: np.ndarray, frame: GridFrame, gateway: Gateway, heading: float,
                config: StarConfig = StarConfig()) -> str:
    """:func:`band_law` by the config's band, and where that finds no wall (``none``), by its
    ``wide_band_m`` when it has one."""
    law = band_law(occupied, frame, gateway, heading, config)
    if config.wide_band_m is None or law in (MIDLINE, DEADEND) or gateway.clearance_m < config.wide_min_halfwidth_m:
        return law
    if law != NONE and not config.wide_walls_midline:
        return law       # a wall law the wide band may not change: no need to ask it
    wall_m, open_m = config.wide_band_m
    wide = band_law(occupied, frame, gateway, heading, config._replace(law_wall_m=wall_m, law_open_m=open_m))
    if law == NONE or (config.wide_walls_midline and wide == MIDLINE):
        # a wall-following law by the band above whose other wall stands within the wide band
        # (a 3-5 m corridor read off its axis): midline, as the wide band (and the truth) names it
        return wide
    return law


def band_law(occupied: np.ndarray, frame: GridFrame, gateway: Gateway, heading: float,
             config: StarConfig = StarConfig()) -> str:
    """The law for leaving through `gateway` along `heading`: walls beside the axis beyond it.

    The walls are judged from the first point along the axis (up to `law_search_m` beyond
    the gateway) that has a wall within `law_wall_m` on either side, over `law_sample_m`
    from there: a fragment leaving an open space (an atrium, a hall) is judged on the
    corridor it enters, as the simulator's rule does, so that the law does not depend on
    how much of the open space the LPM happened to see."""
    lo, hi = config.law_sample_m
    start = lo
    for t in np.arange(lo, config.law_search_m + 1e-9, frame.resolution * 5):
        p = (gateway.point[0] + t * math.cos(heading), gateway.point[1] + t * math.sin(heading))
        if (_wall_within(occupied, frame, p, heading + math.pi / 2, config.law_wall_m)
                or _wall_within(occupied, frame, p, heading - math.pi / 2, config.law_wall_m)):
            start = float(t)
            break
    samples = np.linspace(start, start + (hi - lo), 5)
    left = right = left_near = right_near = 0
    for t in samples:
        p = (gateway.point[0] + t * math.cos(heading), gateway.point[1] + t * math.sin(heading))
        left += _wall_within(occupied, frame, p, heading + math.pi / 2, config.law_wall_m)
        right += _wall_within(occupied, frame, p, heading - math.pi / 2, config.law_wall_m)
        left_near += _wall_within(occupied, frame, p, heading + math.pi / 2, config.law_open_m)
        right_near += _wall_within(occupied, frame, p, heading - math.pi / 2, config.law_open_m)
    has_left = left * 2 > len(samples)
    has_right = right * 2 > len(samples)
    # A wall-following law needs the other side clearly open (the simulator's
    # band, sim/laws.py): a corridor of borderline width is midline.
    if (has_left or has_right) and left_near * 2 > len(samples) and right_near * 2 > len(samples):
        return MIDLINE
    if has_left:
        return LEFTWALL
    if has_right:
        return RIGHTWALL
    return NONE


def _segments_cross(p, d, a, b) -> float | None:
    """Distance along ray p + t*d (t > 0) to segment a-b, or None."""
    ex, ey = b[0] - a[0], b[1] - a[1]
    den = d[0] * ey - d[1] * ex
    if abs(den) < 1e-12:
        return None
    wx, wy = a[0] - p[0], a[1] - p[1]
    t = (wx * ey - wy * ex) / den
    u = (wx * d[1] - wy * d[0]) / den
    return t if t > 0 and 0.0 <= u <= 1.0 else None


def _extended(gw: Gateway, margin: float):
    (ax, ay), (bx, by) = gw.ends
    length = math.hypot(bx - ax, by - ay) or 1.0
    ux, uy = (bx - ax) / length, (by - ay) / length
    return (ax - ux * margin, ay - uy * margin), (bx + ux * margin, by + uy * margin)


def project_inward(graph: SkeletonGraph, frame: GridFrame, gw: Gateway, others: list[Gateway],
                   config: StarConfig = StarConfig()) -> tuple[Gateway | None, str]:
    """Project gateway `gw` inward across the LPM (paper footnote 4).

    Returns (the facing gateway it meets, "") when the fragment continues, else
    (None, law of the inward dstate): ``deadend`` when it meets an obstacle first, ``none``
    when it runs further than law_wall_m from every obstacle (and, with ``wide_band_m``, further
    than the wide band's wall distance too) or off the known map."""
    inward = gw.outward_rad + math.pi
    d = (math.cos(inward), math.sin(inward))
    rc = frame.to_cell(gw.point)
    end_rc, blocked = ray_to_obstacle(graph.blocked, rc, inward, 2 * max(graph.free.shape))
    end_xy = frame.to_world(end_rc)
    wall_dist = math.hypot(end_xy[0] - gw.point[0], end_xy[1] - gw.point[1])
    best = None
    cos_limit = math.cos(math.radians(config.pair_angle_deg))
    for other in others:
        if other is gw:
            continue
        facing = math.cos(other.outward_rad - inward)
        if facing < cos_limit:
            continue
        a, b = _extended(other, config.pair_margin_m)
        t = _segments_cross(gw.point, d, a, b)
        if t is not None and t <= wall_dist + config.pair_margin_m and (best is None or t < best[0]):
            best = (t, other)
    if best is not None:
        return best[1], ""
    law = _terminal_law(graph, frame, gw.point, d, wall_dist, config.law_wall_m)
    if law == NONE and config.wide_band_m is not None and gw.clearance_m >= config.wide_min_halfwidth_m:
        # a wide corridor's dead end: its end wall more than law_wall_m from the axis' sides
        law = _terminal_law(graph, frame, gw.point, d, wall_dist, config.wide_band_m[0])
    if law == NONE or not blocked:
        return None, NONE
    # blocked by a wall actually seen, or only by unexplored space (which supports no law)?
    r, c = int(end_rc[0]), int(end_rc[1])
    k = 2
    seen_wall = graph.occupied[max(0, r - k):r + k + 1, max(0, c - k):c + k + 1].any()
    return None, DEADEND if seen_wall else NONE


def _terminal_law(graph: SkeletonGraph, frame: GridFrame, start, d, wall_dist: float, law_wall_m: float) -> str:
    """``none`` when the projection from ``start`` along ``d`` (a unit vector), ``wall_dist``
    metres to the first obstacle, leaves the known map or runs further than ``law_wall_m``
    from every obstacle (no control law is supported there); else ``deadend`` (to be judged
    further by the caller)."""
    n_steps = max(2, int(wall_dist / frame.resolution))
    for s in np.linspace(0, wall_dist, n_steps):
        cell = np.round(frame.to_cell((start[0] + s * d[0], start[1] + s * d[1]))).astype(int)
        if not (0 <= cell[0] < graph.free.shape[0] and 0 <= cell[1] < graph.free.shape[1]):
            return NONE
        if graph.clearance_m[cell[0], cell[1]] > law_wall_m:
            return NONE
    return DEADEND


def star_from_gateways(graph: SkeletonGraph, frame: GridFrame, gateways: list[Gateway], center,
                       arrival_heading: float | None = None, config: StarConfig = StarConfig()) -> Star:
    """Pair gateways into fragments, give each direction its law and order them clockwise."""
    openers = [g for g in gateways if g.opens_fragment]
    partner: dict[int, int] = {}
    inward_law: dict[int, str] = {}
    proposals = {}
    for i, g in enumerate(openers):
        other, law = project_inward(graph, frame, g, openers, config)
        if other is None:
            inward_law[i] = law
        else:
            proposals[i] = openers.index(other)
    # a fragment continues when the projections agree, or one projection meets a gateway whose
    # own projection meets nothing else
    for i, j in sorted(proposals.items()):
        if i in partner or j in partner:
            continue
        if proposals.get(j, i) == i:
            partner[i], partner[j] = j, i
    for i in range(len(openers)):
        if i not in partner and i not in inward_law:
            _, law = project_inward(graph, frame, openers[i], [], config)
            inward_law[i] = law

    raw: list[tuple[float, str, Gateway, bool, int, int]] = []  # heading, law, gw, outward, fragment, key
    fragment_of: dict[int, int] = {}
    for i in range(len(openers)):
        if i in fragment_of:
            continue
        f = len(set(fragment_of.values()))
        fragment_of[i] = f
        if i in partner:
            fragment_of[partner[i]] = f
    for i, g in enumerate(openers):
        raw.append((g.outward_rad, control_law(graph.blocked, frame, g, g.outward_rad, config), g, True,
                    fragment_of[i], i))
        if i not in partner:
            raw.append((g.outward_rad + math.pi, inward_law[i], g, False, fragment_of[i], i))

    start = arrival_heading if arrival_heading is not None else (raw[0][0] if raw else 0.0)

    if raw:
        nearest = min(raw, key=lambda it: angle_diff(it[0], start))
        start = nearest[0]
    order = sorted(raw, key=lambda it: ((start - it[0]) % TAU, it[5], it[3]))
    index_of = {(it[5], it[3]): k for k, it in enumerate(order)}
    dstates = []
    for it in order:
        heading, law, g, outward, frag, key = it
        if outward and key in partner:
            rev = index_of[(partner[key], True)]
        else:
            rev = index_of[(key, not outward)]
        dstates.append(StarDstate(float(wrap_angle(heading)), law, rev, g, outward, frag))
    return Star(tuple(dstates), (float(center[0]), float(center[1])), tuple(gateways))


def star_at(graph: SkeletonGraph, frame: GridFrame, core: int, arrival_heading: float | None = None,
            gateway_config: GatewayConfig = GatewayConfig(), star_config: StarConfig = StarConfig(),
            ) -> Star:
    """The star of the place whose core is skeleton node `core`."""
    gws = place_gateways(graph, core, frame, gateway_config)
    star = star_from_gateways(graph, frame, gws, frame.to_world(graph.nodes[core]), arrival_heading, star_config)
    return star._replace(core_clearance_m=graph.node_clearance(core))


def extract_star(lpm: LocalPerceptualModel, near_xy=None, arrival_heading: float | None = None,
                 skeleton_config: SkeletonConfig = SkeletonConfig(),
                 gateway_config: GatewayConfig = GatewayConfig(),
                 star_config: StarConfig = StarConfig(),
                 cores_config: PlaceCoreConfig = PlaceCoreConfig()) -> Star | None:
    """The star of the place nearest `near_xy` (default: the LPM centre), or None if the LPM shows
    no place there (see perception.places.find_place_cores)."""
    graph = build_skeleton_graph(lpm.occupancy(), lpm.resolution, skeleton_config)
    frame = GridFrame(lpm.origin, lpm.resolution)
    xy = near_xy if near_xy is not None else lpm.center
    cores = find_place_cores(graph, frame, cores_config)
    if not cores:
        return None
    core = min(cores, key=lambda c: math.hypot(c.xy[0] - xy[0], c.xy[1] - xy[1]))
    return star_at(graph, frame, core.node, arrival_heading, gateway_config, star_config)
