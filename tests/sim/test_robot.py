"""The robot: collisions, determinism, kidnapping; odometry drift statistics."""
import math

import numpy as np
import pytest

from perception.angles import angle_diff, wrap_angle
from sim.geometry import Pose, point_segment_distance, rectangle, union_boundary
from sim.odometry import Odometry, OdometryConfig
from sim.robot import Robot, step_together
from sim.world import World


def box():
    return World("box", union_boundary([rectangle(0, 0, 6, 4)]), Pose(1.0, 2.0, 0.0))


def test_walls_stop_the_robot():
    world = box()
    robot = Robot(world, seed=0)
    for _ in range(80):                                   # 8 s at 1 m/s towards a wall 5 m away
        robot.step(1.0, 0.0)
        assert point_segment_distance(np.array([robot.pose[:2]]), world.walls)[0] >= robot.radius - 0.02
    assert robot.pose.x == pytest.approx(6.0 - robot.radius, abs=0.03)
    # driving diagonally into a corner, then spinning against it: still never inside a wall
    for k in range(60):
        robot.step(1.0, 1.0 if k % 20 < 10 else -1.0)
        assert point_segment_distance(np.array([robot.pose[:2]]), world.walls)[0] >= robot.radius - 0.02


def test_velocity_commands_are_followed_in_free_space():
    robot = Robot(box(), Pose(3.0, 2.0, 0.0), seed=0)
    for _ in range(10):
        robot.step(0.5, 0.0)
    assert robot.pose.x == pytest.approx(3.5, abs=0.02)
    for _ in range(10):
        robot.step(0.0, math.pi / 2)
    assert angle_diff(robot.pose.theta, math.pi / 2) < 0.05


def _run(seed):
    robot = Robot(box(), seed=seed)
    for k in range(60):
        robot.step(0.6, 0.8 * math.sin(k / 7))
    return robot


def test_same_seed_same_run_exactly():
    a, b = _run(5), _run(5)
    assert a.trajectory == b.trajectory
    assert a.odom_trajectory == b.odom_trajectory
    assert np.array_equal(a.scan.ranges, b.scan.ranges)
    c = _run(6)
    assert c.odom_trajectory != a.odom_trajectory
    assert np.allclose(c.trajectory, a.trajectory)   # the physics itself is not random


def test_kidnapping_moves_the_robot_but_not_its_odometry():
    robot = Robot(box(), seed=0)
    for _ in range(5):
        robot.step(0.5, 0.0)
    odom = robot.odom
    robot.kidnap(Pose(4.0, 1.0, 1.0))
    assert robot.odom == odom
    assert robot.pose == pytest.approx((4.0, 1.0, 1.0))
    assert robot.kidnaps == [len(robot.trajectory) - 1]
    robot.step(0.5, 0.0)
    assert robot.pose.y > 1.0 and robot.odom.x > odom.x          # odometry moves on from where it was


def _drive(config, seed, steps, ds, dth):
    odo = Odometry(Pose(0.0, 0.0, 0.0), config, np.random.default_rng(seed))
    for _ in range(steps):
        odo.update(ds, dth)
    return odo


def test_odometry_drift_statistics_straight():
    cfg = OdometryConfig(trans_noise=0.03, rot_noise=0.02, drift=0.02)
    ends = np.array([_drive(cfg, s, 100, 0.1, 0.0).pose for s in range(400)])   # 10 m each
    assert abs(ends[:, 0].mean() - 10.0) < 0.02
    assert ends[:, 0].std() == pytest.approx(0.03 * math.sqrt(10), rel=0.15)
    assert ends[:, 2].std() == pytest.approx(0.02 * math.sqrt(10), rel=0.15)
    assert abs(ends[:, 2].mean()) < 0.01
    # heading drift bends the path: lateral spread grows like distance^1.5
    assert ends[:, 1].std() > 0.05


def test_odometry_drift_statistics_turning_in_place():
    cfg = OdometryConfig(trans_noise=0.03, rot_noise=0.05, drift=0.02)
    ends = np.array([_drive(cfg, s, 40, 0.0, math.pi / 20).pose for s in range(400)])  # one full turn
    err = wrap_angle(ends[:, 2])
    assert err.std() == pytest.approx(0.05 * math.sqrt(2 * math.pi), rel=0.15)
    assert np.allclose(ends[:, :2], 0.0)                    # no translation from turning


def test_noise_free_odometry_is_exact():
    cfg = OdometryConfig(0.0, 0.0, 0.0)
    odo = _drive(cfg, 0, 40, 0.1, math.pi / 80)            # a quarter circle 4 m long
    r = 4.0 / (math.pi / 2)
    assert odo.pose == pytest.approx((r, r, math.pi / 2), abs=1e-3)
    assert odo.distance == pytest.approx(4.0)


def test_robots_sharing_a_space_bump_into_each_other():
    world = box()
    space = world.make_space()
    a = Robot(world, Pose(2.0, 2.0, 0.0), seed=0, space=space)
    b = Robot(world, Pose(4.0, 2.0, math.pi), seed=1, space=space)
    for _ in range(30):                                  # head on at 0.5 m/s each, for 3 s
        step_together([a, b], [(0.5, 0.0), (0.5, 0.0)])
    assert a.time == pytest.approx(3.0) and b.time == pytest.approx(3.0)
    gap = math.hypot(a.pose.x - b.pose.x, a.pose.y - b.pose.y)
    assert gap >= a.radius + b.radius - 0.03
    alone = Robot(world, Pose(2.0, 2.0, 0.0), seed=0)    # its own space: nothing in the way
    for _ in range(30):
        alone.step(0.5, 0.0)
    assert alone.pose.x > a.pose.x + 0.3
