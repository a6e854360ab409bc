"""The simulator's noise knobs: each does what it says, and the defaults are
the simulator's standing behaviour."""
import math

import numpy as np
import pytest

from sim.geometry import Pose
from sim.noise import SimNoise
from sim.robot import Robot
from sim.worlds import load


def _drive(robot, steps=40):
    for k in range(steps):
        robot.step(0.5, 0.3 if k % 10 < 3 else 0.0)
    return robot


def test_default_noise_is_the_default_robot_draw_for_draw():
    world = load("tmaze")
    a = _drive(Robot(world, seed=3))
    b = _drive(Robot(world, seed=3, **SimNoise().robot_kwargs()))
    assert a.odom == b.odom and a.pose == b.pose
    assert np.array_equal(a.scan.ranges, b.scan.ranges)
    assert SimNoise().label() == "default" and SimNoise.parse("default") == SimNoise()


def test_dropped_scans_keep_the_previous_scan():
    world = load("tmaze")
    robot = Robot(world, seed=1, **SimNoise(drop_scans=0.5).robot_kwargs())
    stale = 0
    for _ in range(200):
        before = robot.scan
        robot.step(0.2, 0.0)
        stale += robot.scan is before
    assert 60 < stale < 140
    fresh = Robot(world, seed=1)
    for _ in range(20):
        before = fresh.scan
        fresh.step(0.2, 0.0)
        assert fresh.scan is not before


def test_range_noise_sets_the_spread_of_the_ranges():
    world = load("tmaze")
    pose = Pose(0.0, 3.0, math.pi / 2)
    quiet = Robot(world, pose, seed=0, **SimNoise(range_noise=0.0).robot_kwargs()).scan.ranges
    noisy = Robot(world, pose, seed=0, **SimNoise(range_noise=0.1).robot_kwargs()).scan.ranges
    ok = np.isfinite(quiet)
    assert np.all(quiet[ok] == Robot(world, pose, seed=5, **SimNoise(range_noise=0.0).robot_kwargs())
                  .scan.ranges[ok])
    assert 0.07 < float(np.std(noisy[ok] - quiet[ok])) < 0.13


def test_odometry_drift_grows_the_heading_error():
    world = load("around-the-block")

    def spread(drift):
        errs = []
        for seed in range(12):
            r = Robot(world, seed=seed, **SimNoise(odometry_drift=drift).robot_kwargs())
            for _ in range(80):
                r.step(0.5, 0.0)
            errs.append((r.odom.theta - r.pose.theta + math.pi) % (2 * math.pi) - math.pi)
        return float(np.std(errs))

    assert spread(0.1) > 3 * spread(0.01)


def test_stop_error_coasts_on_after_a_halt():
    world = load("around-the-block")
    assert Robot(world, seed=0).halt() == 0.0
    moved = []
    for seed in range(10):
        r = Robot(world, seed=seed, **SimNoise(stop_error=0.4).robot_kwargs())
        x0 = r.pose.x
        extra = r.halt()
        moved.append(r.pose.x - x0)
        assert extra >= 0 and abs((r.pose.x - x0) - extra) < 0.1
    assert 0.1 < float(np.mean(moved)) < 0.7          # E|N(0, 0.4^2)| = 0.32 m


def test_parse_reads_the_label_back_and_names_bad_input():
    n = SimNoise.parse("range-noise=0.05,drop_scans=0.1")
    assert n == SimNoise(range_noise=0.05, drop_scans=0.1)
    assert SimNoise.parse(n.label()) == n
    with pytest.raises(ValueError, match="KEY=VALUE"):
        SimNoise.parse("loud=3")
    with pytest.raises(ValueError, match="not a number"):
        SimNoise.parse("stop_error=x")
    with pytest.raises(ValueError, match=">= 0"):
        SimNoise(stop_error=-1)
    with pytest.raises(ValueError, match="probability"):
        SimNoise(drop_scans=1.0)
