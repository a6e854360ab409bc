"""Matching one scan against a local map of recent scans by point-to-line ICP,
and the scan matcher's settings (perception.scanmatch, steps 1-4; issue 11).

Poses are (x, y, theta) arrays in metres and radians. Deterministic (numpy and
scipy's cKDTree). Imports nothing from sim or bridge.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy.spatial import cKDTree

from perception.angles import wrap_angle
from perception.poses import relative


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


# --- points of a robot frame in the world -----------------------------------------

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
