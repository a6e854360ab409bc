"""A hall's look read from scan-matched poses (:mod:`bridge.agents.lookmatch`,
issue 13, session 15).

The hall is place 2 of ``random-office:5:16002`` (a develop world since
session 15; FRESH14 scored it at session 14): 7 m square, one corridor east
and one west, true star (midline, midline). The robot's scans are taken on the
look path of that run's visit 34 (in from the east corridor, then four legs
round the hall) and their odometry poses given a heading error growing to
6 degrees over the look, with the positions integrated along the erring
heading, as wheel odometry does.
"""
from __future__ import annotations

import math

import pytest

from bridge.agents import lookmatch
from bridge.agents.lookmatch import anchored, matched_buffer
from bridge.agents.seeing import star_config
from perception.detector import star_from_scans
from perception.lpm import Pose, make_scan
from sim.geometry import Pose as SimPose
from sim.robot import Robot
from sim.worlds import load

#: The look of visit 34, metres from the hall's centre (true frame).
LOOK = [(4.7, 0.0), (0.0, 0.0), (-1.4, -1.4), (1.1, -1.5), (1.5, 1.4), (-1.3, 1.4), (-1.5, 0.0), (0.0, 0.0)]
RAMP = math.radians(6.0)


def _heading_errors(buffer, truth) -> list[float]:
    """Each pose's heading error (rad) relative to the last pose's."""
    last, last_true = buffer[-1][1], truth[-1][1]
    return [math.remainder((p.theta - last.theta) - (t.theta - last_true.theta), 2 * math.pi)
            for (_, p), (_, t) in zip(buffer, truth)]


@pytest.fixture(scope="module")
def look():
    """(the hall's true star, the scans with true poses, the same scans with drifting odometry)."""
    world = load("random-office:5:16002")
    hall = world.truth.places[2]
    poses = []
    for (ax, ay), (bx, by) in zip(LOOK, LOOK[1:]):
        n = max(1, int(math.hypot(bx - ax, by - ay) / 0.05))
        heading = math.atan2(by - ay, bx - ax)
        poses += [(hall.x + ax + (bx - ax) * k / n, hall.y + ay + (by - ay) * k / n, heading)
                  for k in range(n)]
    robot = Robot(world, pose=SimPose(*poses[0]), seed=0)
    truth, odom = [], []
    ox, oy = poses[0][:2]
    for k, (x, y, th) in enumerate(poses):
        robot.kidnap(SimPose(x, y, th))
        scan = make_scan(robot.scan.ranges, robot.scan.angles, robot.scan.max_range)
        err = RAMP * k / (len(poses) - 1)
        if k:
            dx, dy = x - poses[k - 1][0], y - poses[k - 1][1]
            ox += math.cos(err) * dx - math.sin(err) * dy
            oy += math.sin(err) * dx + math.cos(err) * dy
        truth.append((scan, Pose(x, y, th)))
        odom.append((scan, Pose(ox, oy, th + err)))
    return hall.star, truth, odom


def test_anchored_moves_the_poses_rigidly_onto_the_last() -> None:
    poses = [(0.0, 0.0, 0.0), (1.0, 0.0, 0.5), (1.0, 2.0, 1.0)]
    last = Pose(5.0, 5.0, 1.0 + math.pi / 2)
    moved = anchored(poses, last)
    assert moved[-1] == pytest.approx(last)
    for (a, b), (p, q) in zip(zip(poses, poses[1:]), zip(moved, moved[1:])):
        assert math.hypot(q.x - p.x, q.y - p.y) == pytest.approx(math.hypot(b[0] - a[0], b[1] - a[1]))
        assert q.theta - p.theta == pytest.approx(b[2] - a[2])
    assert moved[0].theta == pytest.approx(math.pi / 2)


def test_matching_takes_the_heading_error_out_of_a_look(look) -> None:
    true_star, truth, odom = look
    before = _heading_errors(odom, truth)
    assert max(map(abs, before)) == pytest.approx(RAMP, abs=1e-6)
    matched = matched_buffer(odom)
    assert tuple(matched[-1][1]) == pytest.approx(tuple(odom[-1][1]))   # the pose where the robot stands
    assert max(map(abs, _heading_errors(matched, truth))) < math.radians(1.0)
    last = matched[-1][1]
    star = star_from_scans(matched, (last.x, last.y), last.theta + math.pi, star_config())
    assert [d.law for d in star.dstates] == [d.law for d in true_star] and len(star.dstates) == 2


def test_the_switch_off_keeps_the_look_as_it_was(monkeypatch) -> None:
    monkeypatch.setattr(lookmatch, "MATCH_LOOK", False)
    monkeypatch.setattr(lookmatch, "second_look", lambda agent, star, axis, config, tol: ("looked", star))
    agent = type("Agent", (), {"buffer": [1, 2, 3]})()
    assert lookmatch.look(agent, "star", 0.0, None, 1.0) == ("looked", "star")
    assert agent.buffer == [1, 2, 3]
