"""Places along a recorded run, read pass by pass (issue 11: real front lasers).

A recorded log has a 180-degree front laser and a scan every half metre or
so: no single scan, and no grid that follows the robot, shows a place whole.
Here every place question is asked of the *pass*: the scans of the stretch of
trajectory around the point in question that stays within ``window_m`` of it
(scans before and after: the approach sees what lies ahead, the departure
what lay behind), at most ``max_path_m`` of path either way so that the
drift of raw odometry does not smear the grid.  Nothing seen on another pass
enters, so two passes through one place see it alike.

1. Keyframes every ``step_m`` of path.  At each, the pass grid (an LPM
   centred on the robot) is skeletonised (perception.skeleton) and the place
   cores within ``reach_m`` of the robot (junctions, dead ends, sharp turns:
   perception.places) are tried nearest first; the first whose star is a
   place (Beeson et al. section 4.2-4.3: gateways bound it, fragments leave
   it) makes the keyframe a place keyframe, at that core.
2. Doors (``door_rule``): a gateway narrower than a corridor opens a path
   fragment only when the free space beyond it is at least ``door_depth_m``
   deep (a room, not a niche) and, with ``door_rule="crossed"``, when the
   pass's trajectory goes through it (the docs/log-truth.md rule: a door is
   no place unless the route goes through it); ``"seen"``: every such door;
   ``"never"``: the gateway module's own rule alone.
3. Consecutive place keyframes whose cores lie within ``same_place_m`` of
   the first are one detection: (first record, last record, median core).
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np

from perception.angles import angle_diff
from perception.gateways import Gateway, GatewayConfig, place_gateways
from perception.grid_rays import GridFrame, ray_to_obstacle
from perception.lpm import FREE, LpmConfig, build_lpm
from perception.passgrid import Crop, PassGrid
from perception.places import PlaceCoreConfig, find_place_cores
from perception.skeleton import SkeletonConfig, SkeletonGraph
from perception.skeleton_cache import build_cached_skeleton_graph
from perception.star import Star, StarConfig, star_from_gateways
from perception.startidy import with_ending_fragment
from perception.tubestar import TubeConfig, tube_star


class PassConfig(NamedTuple):
    """step_m: path between two keyframes. window_m: a pass is the scans within this of
    the point asked about, ... max_path_m: ... and within this much path of it.
    scan_step_m, scan_turn_deg: a scan is used when the robot moved or turned this much
    since the last one used (raw logs carry every scan).
    reach_m: a place core this close to the robot makes a place keyframe.
    same_place_m: consecutive place keyframes whose cores are this close: one detection,
    join_gap_m: ... when at most this much path lies between them; hall_factor: a wide
    place's (core clearance at least hall_clearance_m) keyframes join within this times
    that clearance, at most max_hall_m.
    door_rule: never | seen | crossed (module docstring).
    door_halfwidth_m: half the narrowest opening that is a door; door_depth_m: free space
    at least this deep beyond it (a niche is shallower).
    doors_end_here: a door is a fragment that ends here (its inward dstate deadend), never
    paired through the place with another: whether a door was seen, open, on a pass is
    chance, and a door missing then changes the star by one fragment, not its pairing;
    door_separation_deg: a door this close in heading to a dstate already there is left out.
    skip_slack_m: after a keyframe whose nearest place core lies d metres away, the
    keyframes of the next d - reach_m - skip_slack_m metres of path are not analysed
    (inf: never skip), at most max_skip_m.
    ring_radii_m: a keyframe whose free space crosses circles of these radii around the
    robot as a plain corridor does (plain_corridor_ring) is not analysed: the skeleton
    is what costs, and most of a run is corridor. () analyses every keyframe."""

    lpm: LpmConfig = LpmConfig(resolution_m=0.1)
    skeleton: SkeletonConfig = SkeletonConfig()
    gateway: GatewayConfig = GatewayConfig()
    star: StarConfig = StarConfig()
    cores: PlaceCoreConfig = PlaceCoreConfig()
    step_m: float = 0.5
    window_m: float = 5.0
    max_path_m: float = 15.0
    scan_step_m: float = 0.15
    scan_turn_deg: float = 10.0
    reach_m: float = 1.5
    same_place_m: float = 2.5
    join_gap_m: float = 3.0
    neighbourhood_m: float = 2.5
    hall_factor: float = 3.0
    hall_clearance_m: float = 1.0
    max_hall_m: float = 3.5
    door_rule: str = "seen"
    door_halfwidth_m: float = 0.25
    door_depth_m: float = 1.5
    ring_radii_m: tuple[float, ...] = (1.8, 2.6)
    widest_core: bool = False
    skip_slack_m: float = 1.0
    max_skip_m: float = 2.0
    star_kind: str = "gateways"
    tube: TubeConfig = TubeConfig()
    doors_end_here: bool = False
    door_separation_deg: float = 30.0


class Run(NamedTuple):
    """A recorded run as arrays: poses (N, 3), path length at each record (N,), and the
    records whose scans are used (the others add little: the robot hardly moved)."""

    records: Sequence
    pose: np.ndarray
    arc: np.ndarray
    used: np.ndarray  # bool (N,)


def make_run(records, config: PassConfig = PassConfig()) -> Run:
    pose = np.array([tuple(r.pose) for r in records], dtype=float).reshape(-1, 3)
    steps = np.hypot(*np.diff(pose[:, :2], axis=0).T) if len(pose) > 1 else np.zeros(0)
    arc = np.concatenate([[0.0], np.cumsum(steps)])
    used = np.zeros(len(pose), dtype=bool)
    last = None
    turn = math.radians(config.scan_turn_deg)
    for i in range(len(pose)):
        if (last is None or math.dist(pose[i, :2], pose[last, :2]) >= config.scan_step_m
                or abs(math.remainder(pose[i, 2] - pose[last, 2], 2 * math.pi)) >= turn):
            used[i] = True
            last = i
    return Run(records, pose, arc, used)


def pass_window(run: Run, k: int, xy, config: PassConfig) -> tuple[int, int]:
    """(lo, hi): the records around k that stay within window_m of ``xy`` and within
    max_path_m of path of record k."""
    lo = hi = k
    n = len(run.pose)
    while (lo > 0 and run.arc[k] - run.arc[lo - 1] <= config.max_path_m
           and math.dist(run.pose[lo - 1, :2], xy) <= config.window_m):
        lo -= 1
    while (hi + 1 < n and run.arc[hi + 1] - run.arc[k] <= config.max_path_m
           and math.dist(run.pose[hi + 1, :2], xy) <= config.window_m):
        hi += 1
    return lo, hi


def _crosses(p, q, a, b) -> bool:
    """Do segments p-q and a-b cross?"""
    def side(u, v, w):
        return (v[0] - u[0]) * (w[1] - u[1]) - (v[1] - u[1]) * (w[0] - u[0])
    return (side(p, q, a) * side(p, q, b) < 0) and (side(a, b, p) * side(a, b, q) < 0)


def route_crosses(trajectory: np.ndarray, gw: Gateway, margin_m: float = 0.2) -> bool:
    """Does the trajectory (K, 2) go through the gateway's line (lengthened by margin_m)?"""
    (ax, ay), (bx, by) = gw.ends
    length = math.hypot(bx - ax, by - ay) or 1.0
    ux, uy = (bx - ax) / length, (by - ay) / length
    a = (ax - ux * margin_m, ay - uy * margin_m)
    b = (bx + ux * margin_m, by + uy * margin_m)
    return any(_crosses(trajectory[i], trajectory[i + 1], a, b) for i in range(len(trajectory) - 1))


def is_door(graph: SkeletonGraph, frame: GridFrame, g: Gateway, trajectory, config: PassConfig) -> bool:
    """Is a gateway that opens no corridor fragment a door to treat as one (config.door_rule):
    wide enough, deep free space beyond (a room, not a niche), crossed by the route when
    the rule says so?"""
    if config.door_rule == "never" or g.opens_fragment or g.clearance_m < config.door_halfwidth_m:
        return False
    if _free_depth(graph, frame, g)[1] < config.door_depth_m:
        return False
    return config.door_rule == "seen" or route_crosses(trajectory, g)


def _free_depth(graph: SkeletonGraph, frame: GridFrame, g: Gateway) -> tuple[bool, float]:
    """(ran off the known map, metres of free space) straight beyond a gateway."""
    rc = frame.to_cell(g.point)
    end, hit = ray_to_obstacle(graph.blocked, rc, g.outward_rad, 4 * max(graph.free.shape))
    return not hit, float(math.hypot(*(end - rc))) * graph.resolution


def star_at_core(graph: SkeletonGraph, frame: GridFrame, node: int, trajectory, config: PassConfig,
                 arrival_heading: float | None = None) -> Star:
    """The star of the place at skeleton node ``node``: read by tubes (perception.tubestar)
    or from gateways with doors opened by config.door_rule."""
    if config.star_kind == "tubes":
        return tube_star(graph.clearance_m, frame, frame.to_world(graph.nodes[node]), arrival_heading, config.tube)
    gws = place_gateways(graph, node, frame, config.gateway)
    doors = [g for g in gws if is_door(graph, frame, g, trajectory, config)]
    if not config.doors_end_here:
        gws = [g._replace(opens_fragment=True) if g in doors else g for g in gws]
    star = star_from_gateways(graph, frame, gws, frame.to_world(graph.nodes[node]), arrival_heading, config.star)
    if config.doors_end_here:
        tol = math.radians(config.door_separation_deg)
        for g in sorted(doors, key=lambda d: d.outward_rad):
            star = with_ending_fragment(star, g.outward_rad, tol, g) or star
    return star


def place_at(run: Run, k: int, grid: PassGrid, config: PassConfig
             ) -> tuple[tuple[tuple[float, float], float, Star] | None, float]:
    """((core, its clearance in metres, star) of the place the robot at record k is at, read
    off its pass grid, or None when no place core within reach_m has a star that is a
    place; the distance to the nearest place core of the grid, inf when it has none)."""
    xy = tuple(run.pose[k, :2])
    lo, hi = pass_window(run, k, xy, config)
    grid.set_window({i: (run.records[i].scan, run.records[i].pose) for i in range(lo, hi + 1)
                     if run.used[i] or i == k})
    crop = grid.crop(xy)
    if config.ring_radii_m and all(plain_corridor_ring(crop, xy, r) for r in config.ring_radii_m):
        return None, 0.0
    graph = build_cached_skeleton_graph(crop.occupancy, crop.resolution, config.skeleton)
    frame = GridFrame(crop.origin, crop.resolution)
    cores = find_place_cores(graph, frame, config.cores)
    near = sorted((math.dist(c.xy, xy), c.node, c) for c in cores)
    trajectory = run.pose[lo:hi + 1, :2]
    for dist, _, core in near:
        if dist > config.reach_m:
            break
        star = star_at_core(graph, frame, core.node, trajectory, config)
        if star.is_place():
            return (core.xy, graph.node_clearance(core.node), star), dist
    return None, (near[0][0] if near else math.inf)


def free_arcs(free: np.ndarray, rc, radius_cells: float, samples: int = 90,
              min_run: int = 3) -> list[tuple[float, float]]:
    """(centre angle, angular width) in radians of each run of free cells met going once
    round a circle about cell ``rc`` (runs shorter than ``min_run`` samples ignored)."""
    t = np.arange(samples) * (2 * math.pi / samples)
    r = np.round(rc[0] + radius_cells * np.sin(t)).astype(int)
    c = np.round(rc[1] + radius_cells * np.cos(t)).astype(int)
    ok = (r >= 0) & (r < free.shape[0]) & (c >= 0) & (c < free.shape[1])
    on = np.zeros(samples, dtype=bool)
    on[ok] = free[r[ok], c[ok]]
    if on.all():
        return [(0.0, 2 * math.pi)]
    if not on.any():
        return []
    start = int(np.argmin(on))  # a blocked sample: runs do not wrap past it
    seq = np.roll(on, -start)
    arcs, i = [], 0
    while i < samples:
        if seq[i]:
            j = i
            while j + 1 < samples and seq[j + 1]:
                j += 1
            if j - i + 1 >= min_run:
                arcs.append((float(t[(i + j) // 2 + start - samples * ((i + j) // 2 + start >= samples)]),
                             (j - i + 1) * 2 * math.pi / samples))
            i = j + 1
        else:
            i += 1
    return arcs


def plain_corridor_ring(crop: Crop, xy, radius_m: float, max_width_deg: float = 100.0,
                        min_apart_deg: float = 140.0) -> bool:
    """Does the free space cross the circle of radius_m about ``xy`` as a plain corridor
    does: in exactly two arcs, each narrower than max_width_deg, nearly opposite?"""
    rc = ((xy[1] - crop.origin[1]) / crop.resolution - 0.5, (xy[0] - crop.origin[0]) / crop.resolution - 0.5)
    arcs = free_arcs(crop.occupancy == FREE, rc, radius_m / crop.resolution)
    if len(arcs) != 2 or any(w > math.radians(max_width_deg) for _, w in arcs):
        return False
    return angle_diff(arcs[0][0], arcs[1][0]) >= math.radians(min_apart_deg)


def keyframes(run: Run, step_m: float) -> list[int]:
    """Records every step_m of path (the first and the last included)."""
    out = [0] if len(run.pose) else []
    for i in range(1, len(run.pose)):
        if run.arc[i] - run.arc[out[-1]] >= step_m or i == len(run.pose) - 1:
            out.append(i)
    return out


def detect_places(records, config: PassConfig = PassConfig(),
                  progress=None) -> list[tuple[int, int, tuple[float, float]]]:
    """(first record, last record, core) of each detection along the run (module docstring)."""
    run = make_run(records, config)
    out: list[list] = []  # [first, last, cores, widest clearance]
    keys = keyframes(run, config.step_m)
    grid = PassGrid(run.pose[:, :2], config.lpm)
    skip_until = -math.inf
    for n, k in enumerate(keys):
        if progress and n % 100 == 0:
            progress(n, len(keys))
        if run.arc[k] < skip_until:
            continue
        got, nearest = place_at(run, k, grid, config)
        if got is None:
            # no core can come within reach before the robot has driven towards the nearest
            skip_until = run.arc[k] + min(nearest - config.reach_m - config.skip_slack_m, config.max_skip_m)
            continue
        core, clearance, _ = got
        if out and _same_pass(run, out[-1], k, core, clearance, config, keys[n - 1] == out[-1][1]):
            out[-1][1] = k
            out[-1][2].append(core)
            out[-1][3] = max(out[-1][3], clearance)
        else:
            out.append([k, k, [core], clearance])
    return [(f, l, tuple(float(v) for v in np.median(np.array(cs), axis=0))) for f, l, cs, _ in out]


def _same_pass(run: Run, last: list, k: int, core, clearance: float, config: PassConfig,
               contiguous: bool) -> bool:
    """Is a place keyframe k the detection ``last`` going on: little path since it
    (join_gap_m) and a core near its first one (same_place_m, or hall_factor times the
    clearance of a wide place: an atrium's skeleton has junctions metres apart), or the
    keyframe right after it with a core within neighbourhood_m of its first (the robot
    never left a place neighbourhood: two doors side by side, a turn beside a door)?
    Always measured from the detection's first core, so that a chain of keyframes along
    a corridor cannot grow into one detection."""
    if run.arc[k] - run.arc[last[1]] > config.join_gap_m:
        return False
    if contiguous and math.dist(last[2][0], core) < config.neighbourhood_m:
        return True
    wide = max(clearance, last[3])
    radius = config.same_place_m if wide < config.hall_clearance_m else max(
        config.same_place_m, min(config.hall_factor * wide, config.max_hall_m))
    return math.dist(last[2][0], core) < radius


def visit_scans(run: Run, first: int, last: int, core, config: PassConfig):
    """(lo, hi, scans): the stretch of records around a detection (records first..last,
    centre ``core``) that stays within window_m of the centre, and its (scan, pose) pairs
    that lie within window_m: the pass that a visit's LPM is built from."""
    lo, _ = pass_window(run, first, core, config)
    _, hi = pass_window(run, last, core, config)
    scans = [(run.records[i].scan, run.records[i].pose) for i in range(lo, hi + 1)
             if math.dist(run.pose[i, :2], core) <= config.window_m]
    return lo, hi, scans


def visit_star(run: Run, first: int, last: int, core, arrival_heading: float | None,
               config: PassConfig, lpm: LpmConfig) -> Star | None:
    """The star of a detection (records first..last, centre ``core``): read off an LPM
    (``lpm``: finer than the keyframes') of every scan of the stretch around it that stays
    within window_m of the centre, at the place core nearest the centre; None when the
    LPM shows no place core there."""
    lo, hi, scans = visit_scans(run, first, last, core, config)
    grid = build_lpm(scans, core, lpm)
    graph = build_cached_skeleton_graph(grid.occupancy(), grid.resolution, config.skeleton)
    frame = GridFrame(grid.origin, grid.resolution)
    cores = find_place_cores(graph, frame, config.cores)
    if not cores:
        return None
    best = min(cores, key=lambda c: math.dist(c.xy, core))
    if config.widest_core:
        near = [c for c in cores if math.dist(c.xy, core) <= config.reach_m]
        best = max(near, key=lambda c: (graph.node_clearance(c.node), -math.dist(c.xy, core)), default=best)
    return star_at_core(graph, frame, best.node, run.pose[lo:hi + 1, :2], config, arrival_heading)
