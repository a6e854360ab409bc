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

Steps 1, 5 and the driver are here; matching one scan (steps 2-4, and the
settings, MatchConfig) is perception.icp; step 6 is perception.loopclose.
Deterministic (no randomness; numpy and scipy's cKDTree). Metres and
radians, the log's frame (the first pose is kept). Imports nothing from sim
or bridge.
"""
import math
import time
from typing import NamedTuple, Sequence

import numpy as np

from perception.angles import wrap_angle
from perception.icp import LocalMap, MatchConfig, match_one, scan_points
from perception.loopclose import close_loops
from perception.lpm import Pose
from perception.poses import compose, relative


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
