"""Scan matching: correct a log's drifting odometry poses from its own scans (issue 11).

Perception builds its occupancy grids and stars from the log's poses; with raw
wheel odometry (headings and lengths drift) the scans of one place smear. This
module re-estimates every pose, scan by scan, by matching the scan against a
*local map* of the latest keyframe scans, with the odometry increment as the
prior:

1. A scan is matched when the odometry says the robot moved ``keyframe_m`` or
   turned ``keyframe_deg`` since the last keyframe; its prior is the corrected
   pose of that keyframe moved by the log's own increment between the two
   (what the wheels said). The scans in between follow the odometry from the
   last keyframe (drift over a few decimetres is small, and matching fewer
   scans accumulates less of the matcher's own noise).
2. The scan's beam ends (returns within ``max_range_m``, thinned to one per
   ``voxel_m`` cell) are matched to the local map by point-to-line ICP: each
   beam end is paired with its nearest map point within a shrinking radius,
   and the residual is its distance along that map point's normal (a wall
   constrains only across itself; a normal from the beam end's neighbours in its scan).
   Each Gauss-Newton step minimises these residuals (Huber-weighted, so people
   and glass count less) plus the prior (the odometry increment, with a spread
   that grows with the step), so a direction the walls do not constrain, along
   a featureless corridor, stays where the odometry put it instead of jumping.
3. A match is kept only when enough beam ends agree with the map and the
   correction is plausible for one step; otherwise the prior is kept (the scan
   is "unmatched": odometry alone, as without this module).
4. The matched scan becomes a keyframe of the local map, which holds the latest
   ``map_keyframes`` keyframes (their beam ends and normals, at their
   corrected poses).
5. The whole log is judged last: when its own poses agree with the matched ones
   over every few metres of path (median relative pose, ``trust_*``), the log's
   poses are already consistent with its scans (SLAM-corrected, or good
   odometry) and are kept as they are; matching would only add its own noise
   and, lacking loop closure, a slow drift. Otherwise the matched poses are used.

6. With ``loop_close`` (off by default), loops are closed last. The keyframes form a
   pose graph: a chain of the matched steps (each with its odometry prior's spread,
   ``chain_scale`` of it where the scan was matched). Every ``loop_spacing_m`` of path,
   a keyframe that lies within ``loop_radius_m`` of an earlier keyframe with at least
   ``loop_min_path_m`` of path in between is matched (the same ICP, a weak prior)
   against the map of the keyframes around that earlier one; the match becomes a loop
   edge only when confident: ``loop_min_inliers`` of its beam ends agree, and the walls
   they meet run in enough directions (``loop_min_constraint``) that the match cannot
   slide along a corridor. The graph is relaxed by Gauss-Newton
   (perception.posegraph), loop edges left far out (``loop_chi2``) are dropped as
   wrong, and the relaxed graph is searched again (``loop_rounds``): closing the early
   loops brings the later revisits near enough to be found. Every scan then follows
   its keyframe.

Without step 6 the corrected trajectory still drifts, slowly (right local geometry,
revisits built apart); the topological abducer closes the big loops.

Deterministic (no randomness; numpy and scipy's cKDTree). Metres and
radians, the log's frame (the first pose is kept). Imports nothing from sim
or bridge.
"""
from __future__ import annotations

import math
import time
from typing import NamedTuple, Sequence

import numpy as np
from scipy.spatial import cKDTree

from perception.angles import wrap_angle
from perception.lpm import Pose
from perception.posegraph import Edges, chi2, relax


class MatchConfig(NamedTuple):
    """min_range_m / max_range_m: beam ends used (far ends are sparse and noisy).
    voxel_m: one beam end per cell of this side (near walls would dominate otherwise).
    normal_gap_m: a beam end's wall direction comes from its scan's beam ends within this.
    map_keyframes: keyframes in the local map; keyframe_m / keyframe_deg: motion since
        the last keyframe that makes a scan a keyframe.
    iterations: most Gauss-Newton steps; pair_m: the pairing radius, first and last
        (halved each step down to the last; then steps until the pose settles); huber_m: residuals beyond this count linearly.
    hit_sigma_m: the spread of a residual (weights the data against the prior).
    prior_m, prior_m_per_m: the prior's positional spread, fixed and per metre stepped;
    prior_deg, prior_deg_per_m, prior_deg_per_deg: its heading spread, fixed, per
        metre stepped and per degree turned.
    min_inliers: least share of beam ends within inlier_m of the map for a match.
    max_shift_m / max_turn_deg: a match moving the prior farther than this is refused.
    every_scan: match every scan (not only each keyframe's).
    trust_window_m, trust_m, trust_deg: the log's poses are kept as they are when, over
        stretches of trust_window_m of path, they agree with the matched poses within
        trust_m and trust_deg (medians): odometry already consistent with its scans (a
        SLAM-corrected log), to which matching could only add its own noise and drift
        (negative: never kept). Chosen on the develop logs (per 5 m of path): 0.1 m, twice
        the matcher's median disagreement with a SLAM-corrected log (0.05 m, 0.5-0.6
        degrees); 1.5 degrees, above the default drift proxy's 0.6-0.9 (which matching
        does not improve) and below the strong proxy's 3.4-3.7 (drift.STRONG).
    loop_close: after matching, close loops (step 6; off by default).
    loop_radius_m / loop_min_path_m: a keyframe is matched against an earlier one lying
        within loop_radius_m of it after at least loop_min_path_m of path in between;
        loop_spacing_m: path between two keyframes tried; loop_pair_m: the pairing radius
        of a loop match, first and last; loop_prior_m / loop_prior_deg: its prior's spread
        (the estimated pose, weak: drift); loop_min_inliers: least share of beam ends
        agreeing for a loop to be kept, loop_min_constraint: least spread of their walls'
        directions (function constraint; a corridor's slide is refused); loop_sigma_m / loop_sigma_deg: a loop edge's spread;
        chain_scale: a matched step's spread relative to its odometry prior's;
        loop_chi2: a loop edge left this far out after relaxing is dropped (outlier);
        loop_rounds: detect-and-relax rounds (each finds loops the last one brought near).
        Chosen on the develop Intel log with strong drift seed 0 only (tried: inliers 0.5 /
        0.7 x constraint 0.1 / 0.2; 0.5 let 8-16 wrong loops of 100-350 in, 0.7 three);
        the rest set once, not tuned."""

    min_range_m: float = 0.1
    max_range_m: float = 20.0
    voxel_m: float = 0.05
    normal_gap_m: float = 0.3
    map_keyframes: int = 24
    keyframe_m: float = 0.3
    keyframe_deg: float = 10.0
    iterations: int = 15
    pair_m: tuple[float, float] = (0.5, 0.15)
    huber_m: float = 0.05
    hit_sigma_m: float = 0.05
    prior_m: float = 0.02
    prior_m_per_m: float = 0.1
    prior_deg: float = 0.5
    prior_deg_per_m: float = 2.0
    prior_deg_per_deg: float = 0.05
    min_inliers: float = 0.3
    inlier_m: float = 0.1
    max_shift_m: float = 0.5
    max_turn_deg: float = 10.0
    every_scan: bool = False
    trust_window_m: float = 5.0
    trust_m: float = 0.1
    trust_deg: float = 1.5
    loop_close: bool = False
    loop_radius_m: float = 3.0
    loop_min_path_m: float = 10.0
    loop_spacing_m: float = 1.0
    loop_pair_m: tuple[float, float] = (1.0, 0.15)
    loop_prior_m: float = 1.0
    loop_prior_deg: float = 10.0
    loop_min_inliers: float = 0.7
    loop_min_constraint: float = 0.1
    loop_sigma_m: float = 0.05
    loop_sigma_deg: float = 1.0
    chain_scale: float = 0.5
    loop_chi2: float = 25.0
    loop_rounds: int = 3


class MatchReport(NamedTuple):
    """scans: records read; matched: scans whose match was kept (the rest kept the prior);
    step_shift_mean_m / step_shift_max_m, step_turn_mean_deg / step_turn_max_deg: how far
        matching moved each scan from its prior (the odometry increment);
    moved_mean_m / moved_max_m, turned_mean_deg / turned_max_deg: how far each output
        pose lies from the log's pose (accumulated corrections);
    agree_m / agree_deg: median disagreement of the log's and the matched relative poses
        over trust_window_m of path;
    used: the matched poses were used (False: the log's poses agreed and were kept);
    seconds: the matcher's own time."""

    scans: int
    matched: int
    step_shift_mean_m: float
    step_shift_max_m: float
    step_turn_mean_deg: float
    step_turn_max_deg: float
    moved_mean_m: float
    moved_max_m: float
    turned_mean_deg: float
    turned_max_deg: float
    agree_m: float
    agree_deg: float
    used: bool
    seconds: float

    def line(self) -> str:
        """One line for a user."""
        verdict = "differ: matched poses used" if self.used else "agree: the log's poses kept as they are"
        return (f"scan matching ({self.seconds:.1f} s): the log's poses and its scans "
                f"({100 * self.agree_m:.0f} cm / {self.agree_deg:.1f} deg per 5 m of path) {verdict}; "
                f"{self.matched} of {self.scans} scans matched, each {100 * self.step_shift_mean_m:.1f} cm / "
                f"{self.step_turn_mean_deg:.2f} deg from its odometry step on average; matched poses "
                f"{self.moved_mean_m:.2f} m / {self.turned_mean_deg:.1f} deg from the log's on average "
                f"(max {self.moved_max_m:.2f} m / {self.turned_max_deg:.1f} deg)")


# --- poses as (x, y, theta) arrays -------------------------------------------------

def relative(a, b) -> np.ndarray:
    """Pose b in the frame of pose a."""
    c, s = math.cos(a[2]), math.sin(a[2])
    dx, dy = b[0] - a[0], b[1] - a[1]
    return np.array([c * dx + s * dy, -s * dx + c * dy, float(wrap_angle(b[2] - a[2]))])


def compose(a, rel) -> np.ndarray:
    """Pose a moved by ``rel`` (given in a's frame)."""
    c, s = math.cos(a[2]), math.sin(a[2])
    return np.array([a[0] + c * rel[0] - s * rel[1], a[1] + s * rel[0] + c * rel[1],
                     float(wrap_angle(a[2] + rel[2]))])


def transform(points: np.ndarray, pose) -> np.ndarray:
    """Points (N x 2) of a robot frame, in the world frame of ``pose``."""
    c, s = math.cos(pose[2]), math.sin(pose[2])
    return points @ np.array([[c, s], [-s, c]]) + np.array([pose[0], pose[1]])


# --- a scan's beam ends and wall directions -------------------------------------------

def scan_points(scan, config: MatchConfig) -> tuple[np.ndarray, np.ndarray]:
    """Beam ends (N x 2, robot frame), thinned to one per voxel, and their wall normals
    (N x 2, unit; NaN where too few ends lie near to tell a wall's direction)."""
    r = np.asarray(scan.ranges, dtype=float)
    ok = np.isfinite(r) & (r < scan.max_range) & (r >= config.min_range_m) & (r <= config.max_range_m)
    a = np.asarray(scan.angles, dtype=float)[ok]
    pts = np.column_stack((r[ok] * np.cos(a), r[ok] * np.sin(a)))
    cells = np.floor(pts / config.voxel_m).astype(np.int64)
    _, first = np.unique(cells, axis=0, return_index=True)
    pts = pts[np.sort(first)]
    return pts, wall_normals(pts, config.normal_gap_m)


def wall_normals(pts: np.ndarray, radius: float, k: int = 8) -> np.ndarray:
    """Each point's wall normal: the least spread direction of its nearest points within
    ``radius`` (at least 3, lying along a line); NaN where there is no such wall."""
    normals = np.full_like(pts, np.nan)
    if len(pts) < 3:
        return normals
    dist, idx = cKDTree(pts).query(pts, k=min(k, len(pts)), distance_upper_bound=radius)
    near = np.isfinite(dist)
    count = near.sum(axis=1)
    nb = pts[np.minimum(idx, len(pts) - 1)] * near[..., None]
    mean = nb.sum(axis=1) / count[:, None]
    d = (pts[np.minimum(idx, len(pts) - 1)] - mean[:, None, :]) * near[..., None]
    sxx, syy, sxy = (d[..., 0] ** 2).sum(1), (d[..., 1] ** 2).sum(1), (d[..., 0] * d[..., 1]).sum(1)
    angle = 0.5 * np.arctan2(2 * sxy, sxx - syy)          # the direction of most spread
    spread = np.hypot(sxx - syy, 2 * sxy)
    lam_min, lam_max = (sxx + syy - spread) / 2, (sxx + syy + spread) / 2
    line = (count >= 3) & (lam_min <= 0.05 * np.maximum(lam_max, 1e-12))
    normals[line] = np.column_stack((-np.sin(angle[line]), np.cos(angle[line])))
    return normals


def rotate(vectors: np.ndarray, theta: float) -> np.ndarray:
    c, s = math.cos(theta), math.sin(theta)
    return vectors @ np.array([[c, s], [-s, c]])


# --- the local map --------------------------------------------------------------

class LocalMap:
    """Beam ends with wall normals of the latest keyframes, in the corrected frame."""

    def __init__(self, config: MatchConfig):
        self.config = config
        self.frames: list[tuple[np.ndarray, np.ndarray]] = []
        self.last_pose: np.ndarray | None = None
        self.points = np.zeros((0, 2))
        self.normals = np.zeros((0, 2))
        self.tree: cKDTree | None = None

    def wants(self, pose: np.ndarray) -> bool:
        """Is a scan at ``pose`` a new keyframe (far enough from the last one)?"""
        if self.last_pose is None:
            return True
        step = relative(self.last_pose, pose)
        return (math.hypot(step[0], step[1]) >= self.config.keyframe_m
                or abs(step[2]) >= math.radians(self.config.keyframe_deg))

    def add(self, points: np.ndarray, normals: np.ndarray, pose: np.ndarray) -> None:
        """Add a scan's beam ends at ``pose`` (only those with a wall direction)."""
        self.fill([(points, normals, pose)])

    def fill(self, scans: list) -> None:
        """Add scans (beam ends, normals, pose), keeping the latest map_keyframes."""
        for points, normals, pose in scans:
            has = np.isfinite(normals[:, 0])
            self.frames.append((transform(points[has], pose), rotate(normals[has], pose[2])))
            self.last_pose = pose
        self.frames = self.frames[-self.config.map_keyframes:]
        self.points = np.concatenate([f[0] for f in self.frames])
        self.normals = np.concatenate([f[1] for f in self.frames])
        self.tree = cKDTree(self.points) if len(self.points) else None


# --- matching one scan ------------------------------------------------------------

def prior_information(step: np.ndarray, config: MatchConfig) -> np.ndarray:
    """Inverse variances (x, y, theta) of the odometry prior for one step."""
    dist = math.hypot(step[0], step[1])
    sigma_m = config.prior_m + config.prior_m_per_m * dist
    sigma_deg = (config.prior_deg + config.prior_deg_per_m * dist
                 + config.prior_deg_per_deg * abs(math.degrees(step[2])))
    return np.array([sigma_m ** -2, sigma_m ** -2, math.radians(sigma_deg) ** -2])


def icp(points: np.ndarray, local: LocalMap, prior: np.ndarray, info: np.ndarray,
        config: MatchConfig) -> np.ndarray:
    """Point-to-line Gauss-Newton from the prior: the pose minimising the Huber-weighted
    distances of the beam ends to the map's walls plus the prior's term."""
    pose = prior.copy()
    inv_var = config.hit_sigma_m ** -2
    first, last = config.pair_m
    for it in range(config.iterations):
        radius = max(last, first * 0.5 ** it)
        world = transform(points, pose)
        dist, idx = local.tree.query(world, distance_upper_bound=radius)
        paired = np.isfinite(dist)
        if paired.sum() < 3:
            break
        q, n = world[paired], local.normals[idx[paired]]
        resid = np.einsum("ij,ij->i", n, q - local.points[idx[paired]])
        arm = q - pose[:2]
        jac = np.column_stack((n[:, 0], n[:, 1], n[:, 1] * arm[:, 0] - n[:, 0] * arm[:, 1]))
        weight = inv_var * np.minimum(1.0, config.huber_m / np.maximum(np.abs(resid), 1e-9))
        off = pose - prior
        off[2] = wrap_angle(off[2])
        hessian = (jac * weight[:, None]).T @ jac + np.diag(info)
        gradient = jac.T @ (weight * resid) + info * off
        delta = -np.linalg.solve(hessian, gradient)
        pose = pose + delta
        pose[2] = wrap_angle(pose[2])
        if abs(delta[0]) + abs(delta[1]) < 1e-3 and abs(delta[2]) < 1e-3 and radius == last:
            break
    return pose


def inlier_share(points: np.ndarray, local: LocalMap, pose: np.ndarray, config: MatchConfig) -> float:
    """Share of the beam ends within ``inlier_m`` of a map point at ``pose``."""
    dist, _ = local.tree.query(transform(points, pose), distance_upper_bound=config.inlier_m)
    return float(np.isfinite(dist).mean()) if len(points) else 0.0


def match_one(points: np.ndarray, local: LocalMap, prior: np.ndarray, step: np.ndarray,
              config: MatchConfig) -> tuple[np.ndarray, bool]:
    """The scan's corrected pose and whether the match was kept (else the prior)."""
    if local.tree is None or len(points) < 10:
        return prior, False
    pose = icp(points, local, prior, prior_information(step, config), config)
    shift = math.hypot(pose[0] - prior[0], pose[1] - prior[1])
    turn = abs(float(wrap_angle(pose[2] - prior[2])))
    if (shift > config.max_shift_m or turn > math.radians(config.max_turn_deg)
            or inlier_share(points, local, pose, config) < config.min_inliers):
        return prior, False
    return pose, True


# --- the whole log --------------------------------------------------------------

def match_poses(poses: Sequence, scans: Sequence, config: MatchConfig = MatchConfig()
                ) -> tuple[np.ndarray, np.ndarray]:
    """Corrected poses (N x 3) of a run's scans, and which scans were matched (N, bool).

    Only a scan whose prior lies a keyframe's step from the last keyframe is matched
    (and joins the map); the scans between follow the odometry from the last keyframe
    (``every_scan``: each scan is matched, its prior taken from the scan before).
    With ``loop_close`` the loops are closed last (step 6, close_loops)."""
    n = len(poses)
    out = np.zeros((n, 3))
    matched = np.zeros(n, dtype=bool)
    if n == 0:
        return out, matched
    local = LocalMap(config)
    out[0] = np.asarray(poses[0][:3], dtype=float)
    first = scan_points(scans[0], config)
    local.add(*first, out[0])
    keys = {0: first}  # the scans the odometry steps start from, with their beam ends and normals
    base = 0          # the scan whose corrected pose the odometry step starts from
    for k in range(1, n):
        step = relative(poses[base], poses[k])
        prior = compose(out[base], step)
        if not (config.every_scan or local.wants(prior)):
            out[k] = prior
            continue
        points, normals = scan_points(scans[k], config)
        out[k], matched[k] = match_one(points, local, prior, step, config)
        if not config.every_scan or local.wants(out[k]):
            local.add(points, normals, out[k])
        base = k
        keys[k] = (points, normals)
    if config.loop_close:
        out = close_loops(out, matched, keys, config)
    return out, matched


# --- step 6: loop closure ----------------------------------------------------------

def close_loops(out: np.ndarray, matched: np.ndarray, keys: dict, config: MatchConfig) -> np.ndarray:
    """The matched poses with their loops closed: the key scans form a pose graph (a chain
    of the matched steps); a key scan back near an earlier one, after enough path, is
    matched against the earlier one's map (a loop edge, kept when confident); the graph is
    relaxed (perception.posegraph), outlying loop edges dropped, and every scan follows its
    key scan. Repeated loop_rounds times: each relaxation brings further revisits near."""
    nodes = np.array(sorted(keys))
    chain = chain_edges(out[nodes], matched[nodes], config)
    graph = out[nodes].copy()
    loops = Edges(*(np.zeros(0, dtype=int),) * 2, np.zeros((0, 3)), np.zeros((0, 3)))
    for _ in range(config.loop_rounds):
        found = find_loops(graph, [keys[k] for k in nodes], loops, config)
        if len(found.i) == len(loops.i):
            break
        loops = found
        graph = relax(out[nodes], join(chain, loops))
        keep = chi2(graph, loops) <= config.loop_chi2
        if not keep.all():
            loops = Edges(*(a[keep] for a in loops))
            graph = relax(out[nodes], join(chain, loops))
    owner = nodes[np.searchsorted(nodes, np.arange(len(out)), side="right") - 1]
    where = np.searchsorted(nodes, owner)
    return np.array([compose(graph[w], relative(out[o], out[k]))
                     for k, (o, w) in enumerate(zip(owner, where))])


def join(a: Edges, b: Edges) -> Edges:
    return Edges(*(np.concatenate([x, y]) for x, y in zip(a, b)))


def chain_edges(keyposes: np.ndarray, matched: np.ndarray, config: MatchConfig) -> Edges:
    """The edges between consecutive key scans: the matched step, with the odometry prior's
    spread (chain_scale of it where the scan was matched)."""
    z = np.array([relative(a, b) for a, b in zip(keyposes[:-1], keyposes[1:])]).reshape(-1, 3)
    info = np.array([prior_information(step, config) for step in z]).reshape(-1, 3)
    info[matched[1:]] /= config.chain_scale ** 2
    idx = np.arange(len(z))
    return Edges(idx, idx + 1, z, info)


def find_loops(graph: np.ndarray, frames: list, loops: Edges, config: MatchConfig) -> Edges:
    """The loop edges: ``loops`` plus, every loop_spacing_m of path, the key scan matched
    against the map of the nearest earlier key scan within loop_radius_m and at least
    loop_min_path_m of path back (its map: the key scans around it), when confident."""
    path = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(graph[:, :2], axis=0).T))])
    tree = cKDTree(graph[:, :2])
    has = set(loops.j.tolist())
    found = [tuple(a) for a in zip(*loops)]
    tried = -np.inf
    for b in range(len(graph)):
        if path[b] - tried < config.loop_spacing_m or b in has:
            continue
        near = [j for j in tree.query_ball_point(graph[b, :2], config.loop_radius_m)
                if path[b] - path[j] >= config.loop_min_path_m]
        if not near:
            continue
        tried = path[b]
        j = min(near, key=lambda c: (np.hypot(*(graph[c, :2] - graph[b, :2])), c))
        edge = loop_match(graph, frames, j, b, path, config)
        if edge is not None:
            found.append((j, b, edge, np.array([config.loop_sigma_m ** -2, config.loop_sigma_m ** -2,
                                                math.radians(config.loop_sigma_deg) ** -2])))
    found.sort(key=lambda e: (e[1], e[0]))
    if not found:
        return loops
    i, j, z, info = zip(*found)
    return Edges(np.array(i), np.array(j), np.array(z), np.array(info))


def loop_match(graph: np.ndarray, frames: list, j: int, b: int, path: np.ndarray,
               config: MatchConfig) -> np.ndarray | None:
    """Key scan b matched against the map of the key scans around j (at most
    map_keyframes, all loop_min_path_m of path before b): b's pose in j's frame, or None
    when the match is not confident (too few beam ends agree, or it moved too far)."""
    half = config.map_keyframes // 2
    around = [c for c in range(max(0, j - half), min(len(graph), j + half + 1))
              if path[b] - path[c] >= config.loop_min_path_m]
    local = LocalMap(config)
    local.fill([(*frames[c], graph[c]) for c in around])
    points = frames[b][0]
    if local.tree is None or len(points) < 10:
        return None
    info = np.array([config.loop_prior_m ** -2, config.loop_prior_m ** -2, math.radians(config.loop_prior_deg) ** -2])
    pose = icp(points, local, graph[b], info, config._replace(pair_m=config.loop_pair_m))
    if (math.hypot(*(pose[:2] - graph[b, :2])) > config.loop_radius_m
            or inlier_share(points, local, pose, config) < config.loop_min_inliers
            or constraint(points, local, pose, config) < config.loop_min_constraint):
        return None
    return relative(graph[j], pose)


def constraint(points: np.ndarray, local: LocalMap, pose: np.ndarray, config: MatchConfig) -> float:
    """How well the walls met at ``pose`` fix a position in every direction: the smaller
    eigenvalue of the mean n n' of the inliers' map normals (0: all walls parallel, a
    corridor that lets the match slide along it; 0.5: walls both ways alike)."""
    dist, idx = local.tree.query(transform(points, pose), distance_upper_bound=config.inlier_m)
    n = local.normals[idx[np.isfinite(dist)]]
    if len(n) < 3:
        return 0.0
    return float(np.linalg.eigvalsh(n.T @ n / len(n))[0])


def scan_matched(records, config: MatchConfig = MatchConfig()):
    """The records with scan-matched poses (scans, odometry and timestamps kept; the
    records themselves when their poses agree with the matched ones, step 5), and a
    MatchReport of what it did."""
    start = time.perf_counter()
    poses = np.array([tuple(r.pose) for r in records], dtype=float).reshape(-1, 3)
    fixed, matched = match_poses(poses, [r.scan for r in records], config)
    agree_m, agree_deg = disagreement(poses, fixed, config.trust_window_m)
    used = agree_m > config.trust_m or agree_deg > config.trust_deg
    out = [r._replace(pose=Pose(float(x), float(y), float(th))) for r, (x, y, th) in zip(records, fixed)]
    return (out if used else list(records),
            report(poses, fixed, matched, (agree_m, agree_deg, used), time.perf_counter() - start))


def disagreement(a: np.ndarray, b: np.ndarray, window_m: float) -> tuple[float, float]:
    """Median difference (m, degrees) of the relative poses of two trajectories of one run
    between each pose and the first pose window_m of a's path further on."""
    if len(a) < 2:
        return 0.0, 0.0
    path = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(a[:, :2], axis=0).T))])
    ahead = np.searchsorted(path, path + window_m)
    trans, rot = [], []
    for i, j in enumerate(ahead):
        if j < len(a):
            ra, rb = relative(a[i], a[j]), relative(b[i], b[j])
            trans.append(math.hypot(ra[0] - rb[0], ra[1] - rb[1]))
            rot.append(abs(math.degrees(float(wrap_angle(ra[2] - rb[2])))))
    return (float(np.median(trans)), float(np.median(rot))) if trans else (0.0, 0.0)


def report(before: np.ndarray, after: np.ndarray, matched: np.ndarray, verdict: tuple[float, float, bool],
           seconds: float) -> MatchReport:
    """How much matching moved the poses, per step and in all, and whether they were used."""
    if len(before) == 0:
        return MatchReport(0, 0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, False, seconds)
    shifts, turns = [0.0], [0.0]
    for k in range(1, len(before)):
        prior = compose(after[k - 1], relative(before[k - 1], before[k]))
        shifts.append(math.hypot(*(after[k, :2] - prior[:2])))
        turns.append(abs(math.degrees(float(wrap_angle(after[k, 2] - prior[2])))))
    moved = np.hypot(*(after[:, :2] - before[:, :2]).T)
    turned = np.degrees(np.abs(wrap_angle(after[:, 2] - before[:, 2])))
    return MatchReport(len(before), int(matched.sum()), float(np.mean(shifts)), float(np.max(shifts)),
                       float(np.mean(turns)), float(np.max(turns)), float(moved.mean()), float(moved.max()),
                       float(turned.mean()), float(turned.max()), *verdict, seconds)
