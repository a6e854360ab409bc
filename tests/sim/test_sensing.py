"""Range finder and geometry: analytic ranges, no-return, fields of view, unions."""
import math

import numpy as np
import pytest

from sim.geometry import Pose, cast_fan, cast_rays, point_segment_distance, rectangle, union_boundary
from sim.lidar import Lidar, LidarConfig
from sim.world import World

ROOM = (10.0, 5.0)


def room_world():
    return World("room", union_boundary([rectangle(0, 0, *ROOM)]), Pose(2.0, 1.5, 0.3))


def analytic_room_range(x, y, a, w=ROOM[0], h=ROOM[1]):
    """Distance from inside the box [0, w] x [0, h] to its wall along angle a."""
    c, s = math.cos(a), math.sin(a)
    ts = []
    if c > 1e-12:
        ts.append((w - x) / c)
    if c < -1e-12:
        ts.append(-x / c)
    if s > 1e-12:
        ts.append((h - y) / s)
    if s < -1e-12:
        ts.append(-y / s)
    return min(ts)


def test_ranges_match_analytic_distances_in_a_room():
    world = room_world()
    lidar = Lidar(LidarConfig(noise=0.0, max_range=30.0))
    pose = Pose(2.0, 1.5, 0.3)
    scan = lidar.scan(world, pose)
    expect = [analytic_room_range(pose.x, pose.y, pose.theta + a) for a in scan.angles]
    assert np.allclose(scan.ranges, expect, atol=1e-9)
    # the beams are CCW from -180 degrees, one per degree
    assert scan.angles[0] == pytest.approx(-math.pi)
    assert np.allclose(np.diff(scan.angles), math.radians(1))


def test_range_noise_is_gaussian_with_the_configured_sigma():
    world = room_world()
    pose = Pose(5.0, 2.5, 0.0)
    lidar = Lidar(LidarConfig(noise=0.02, max_range=30.0), np.random.default_rng(3))
    exact = Lidar(LidarConfig(noise=0.0, max_range=30.0)).scan(world, pose).ranges
    err = np.concatenate([lidar.scan(world, pose).ranges - exact for _ in range(20)])
    assert abs(err.mean()) < 0.002
    assert err.std() == pytest.approx(0.02, rel=0.1)


def test_no_return_beyond_max_range_reads_inf():
    world = World("hall", union_boundary([rectangle(0, -1, 40, 1)]), Pose(1.0, 0.0, 0.0))
    scan = Lidar(LidarConfig(max_range=5.0, noise=0.0)).scan(world, world.start)
    ahead = scan.ranges[np.argmin(np.abs(scan.angles))]
    behind = scan.ranges[0]                          # -180 degrees: the end wall 1 m away
    assert math.isinf(ahead)
    assert behind == pytest.approx(1.0)
    assert not scan.valid.all() and np.all(scan.ranges[scan.valid] <= 5.0)


@pytest.mark.parametrize("fov_deg,beams", [(180, 181), (270, 541), (90, 30), (360, 720)])
def test_fields_of_view_match_brute_force(fov_deg, beams):
    rng = np.random.default_rng(fov_deg)
    segs = np.concatenate([rng.uniform(-8, 8, (60, 2)), rng.uniform(-8, 8, (60, 2))], axis=1)
    world = World("clutter", segs, Pose(0.1, 0.2, 0.7))
    lidar = Lidar(LidarConfig(fov=math.radians(fov_deg), beams=beams, max_range=6.0, noise=0.0))
    scan = lidar.scan(world, world.start)
    brute = cast_rays((0.1, 0.2), 0.7 + scan.angles, segs, 6.0)
    assert np.allclose(scan.ranges, brute, equal_nan=False)
    assert scan.angles[0] == pytest.approx(-math.radians(fov_deg) / 2 if fov_deg < 360 else -math.pi)


def test_cast_fan_equals_brute_force_on_random_walls():
    rng = np.random.default_rng(7)
    for trial in range(20):
        segs = rng.uniform(-10, 10, (int(rng.integers(1, 80)), 4))
        o = rng.uniform(-3, 3, 2)
        start = rng.uniform(-4, 4)
        fast = cast_fan(o, start, 2 * math.pi / 360, 360, segs, 12.0)
        brute = cast_rays(o, start + np.arange(360) * 2 * math.pi / 360, segs, 12.0)
        assert np.allclose(fast, brute)


def test_union_boundary_of_a_cross_is_its_outline():
    walls = union_boundary([rectangle(-10, -1, 10, 1), rectangle(-1, -10, 1, 10)])
    assert len(walls) == 12
    length = np.hypot(walls[:, 2] - walls[:, 0], walls[:, 3] - walls[:, 1]).sum()
    assert length == pytest.approx(4 * (2 + 2 * 9))
    # the crossing itself is open: no wall near the centre
    assert point_segment_distance(np.array([[0.0, 0.0]]), walls)[0] == pytest.approx(math.sqrt(2))
