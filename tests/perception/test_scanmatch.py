"""perception.scanmatch: scan matching against a local map, the odometry step as prior."""
import math

import numpy as np
import pytest

from perception.drift import Drift, drifted
from perception.icp import LocalMap, MatchConfig, match_one, scan_points
from perception.lpm import Pose, Scan
from perception.poses import relative
from perception.scanmatch import scan_matched
from tests.perception import synthetic as syn

FRONT = -math.pi / 2 + np.arange(180) * math.pi / 180      # a 180-degree front laser, 1 degree apart
ROOM = [(-4, -3, 6, -3), (6, -3, 6, 4), (6, 4, -4, 4), (-4, 4, -4, -3),   # a room 10 x 7 m
        (1, 1, 2.5, 1), (2.5, 1, 2.5, 2)]                                 # with a corner of a cupboard
CORRIDOR = [(-100, -1, 100, -1), (-100, 1, 100, 1)]                         # 2 m wide, no end in range


def _scan(walls, pose) -> Scan:
    ranges = syn.segment_ranges(walls, pose, FRONT)
    return Scan(np.where(np.isfinite(ranges), ranges, 81.9), FRONT, 81.0)


def _map_of(walls, poses, config=MatchConfig()) -> LocalMap:
    local = LocalMap(config)
    for p in poses:
        local.add(*scan_points(_scan(walls, p), config), np.array(p, dtype=float))
    return local


def _match(walls, map_poses, truth, prior, step):
    config = MatchConfig()
    points, _ = scan_points(_scan(walls, truth), config)
    return match_one(points, _map_of(walls, map_poses), np.array(prior, dtype=float),
                     np.array(step, dtype=float), config)


def test_a_known_offset_is_recovered():
    truth = (0.5, 0.2, 0.3)
    prior = (0.5 + 0.15, 0.2 - 0.1, 0.3 + math.radians(4))   # odometry 18 cm and 4 degrees off
    pose, kept = _match(ROOM, [(0.0, 0.0, 0.25), (0.3, 0.1, 0.28)], truth, prior, (0.5, 0.0, 0.05))
    assert kept
    assert math.hypot(pose[0] - truth[0], pose[1] - truth[1]) < 0.01
    assert abs(math.degrees(pose[2] - truth[2])) < 0.2


def test_a_corridor_keeps_the_odometry_along_its_axis_and_corrects_across():
    truth = (1.0, 0.1, 0.02)
    prior = (1.0 + 0.12, 0.1 + 0.06, 0.02 + math.radians(3))  # 12 cm along, 6 cm across, 3 degrees
    pose, kept = _match(CORRIDOR, [(0.0, 0.1, 0.0), (0.5, 0.1, 0.01)], truth, prior, (0.5, 0.0, 0.01))
    assert kept
    assert abs(pose[1] - truth[1]) < 0.01 and abs(math.degrees(pose[2] - truth[2])) < 0.2   # across: walls
    assert abs(pose[0] - prior[0]) < 0.02    # along: the walls say nothing, the prior keeps it (no jump)


def test_a_scan_that_does_not_fit_keeps_the_prior():
    other = [(-4, -2.2, 3, -2.2), (3, -2.2, 3, 2.2), (3, 2.2, -4, 2.2)]   # another place: walls the map has not
    points, _ = scan_points(_scan(other, (0.5, 0.0, 0.0)), MatchConfig())
    prior = np.array([0.5, 0.0, 0.0])
    pose, kept = match_one(points, _map_of(ROOM, [(0.0, 0.0, 0.0)]), prior, np.array([0.5, 0.0, 0.0]),
                           MatchConfig())
    assert not kept and np.array_equal(pose, prior)


def _loop():
    world = syn.two_tees()
    return syn.drive(world, [(-4.0, -8.0), (-4.0, 0.0), (4.0, 0.0), (4.0, -8.0), (4.0, 0.0), (-4.0, 0.0)],
                     step=0.3, n_beams=180, max_range=10.0, fov=math.pi)


def _error(truth, records) -> tuple[float, float]:
    """Largest position error (m) and heading error (degrees) of records against truth."""
    pos = max(math.dist(a.pose[:2], b.pose[:2]) for a, b in zip(truth, records))
    head = max(abs(math.degrees(relative(a.pose, b.pose)[2])) for a, b in zip(truth, records))
    return pos, head


@pytest.mark.slow
def test_drifting_odometry_is_corrected_and_true_odometry_kept():
    truth = _loop()
    noisy = drifted(truth, Drift(heading_deg_per_m=1.0, length_scale=1.05, noise_deg_per_m=1.0, seed=1))
    matched, report = scan_matched(noisy)
    before, after = _error(truth, noisy), _error(truth, matched)
    assert before[0] > 1.0 and before[1] > 10.0          # the drift is large ...
    assert after[0] < 0.25 * before[0] and after[1] < 3.0  # ... and matching removes most of it
    assert report.used and report.matched >= 0.9 * len(truth) and report.moved_max_m > 1.0
    assert report.agree_deg > MatchConfig().trust_deg      # the log's poses disagree with its scans
    kept, same = scan_matched(truth)
    assert not same.used and same.agree_deg < MatchConfig().trust_deg / 3
    assert [r.pose for r in kept] == [r.pose for r in truth]      # right odometry is kept as it is
    forced, _ = scan_matched(truth, MatchConfig(trust_m=-1.0, trust_deg=-1.0))
    assert _error(truth, forced)[0] < 0.15                  # and matching it anyway would change it little
    again, _ = scan_matched(noisy)
    assert [r.pose for r in again] == [r.pose for r in matched]   # deterministic


def test_scans_odometry_and_times_are_kept_and_the_first_pose_too():
    records = _loop()[:12]
    moved = [r._replace(pose=Pose(r.pose.x + 0.02 * i, r.pose.y, r.pose.theta)) for i, r in enumerate(records)]
    out, report = scan_matched(moved, MatchConfig(trust_m=-1.0, trust_deg=-1.0))
    assert out[0].pose == moved[0].pose and report.scans == 12 and report.used
    assert all(a.scan is b.scan and a.odom == b.odom and a.timestamp == b.timestamp for a, b in zip(out, moved))
    assert scan_matched([])[1].scans == 0
