"""Free-beam openings, node types (perception/openings.py) and the steady-sum node detector
(perception/freebeam.py) on scans ray-cast analytically against a few wall segments:
corridors 2 m wide, arms 20 m long, a sensor range of 6 m (so corridor ends are out of range)."""
from __future__ import annotations

import math

import numpy as np
import pytest

from perception.angles import angle_diff
from perception.freebeam import DetectorConfig, FreeBeamNodeDetector, detect_nodes
from perception.openings import FreeBeamConfig, NodeType, find_openings, free_runs
from tests.perception.synthetic import segment_ranges

MAX_RANGE = 6.0
ARM = 20.0

#: Walls as (x0, y0, x1, y1) segments, metres.
T_JUNCTION = [(-ARM, 1, ARM, 1), (-ARM, -1, -1, -1), (1, -1, ARM, -1), (-1, -1, -1, -ARM),
              (1, -1, 1, -ARM), (-ARM, -1, -ARM, 1), (ARM, -1, ARM, 1), (-1, -ARM, 1, -ARM)]
STRAIGHT = [(-ARM, 1, ARM, 1), (-ARM, -1, ARM, -1)]
DEAD_END = [(-1, 1, ARM, 1), (-1, -1, ARM, -1), (-1, -1, -1, 1)]  # closed at x = -1, open to +x
L_CORNER = [(-1, -1, ARM, -1), (-1, -1, -1, ARM), (1, 1, ARM, 1), (1, 1, 1, ARM)]  # arms +x, +y
#: A room 4 x 4 m with a 0.5 m gap in its east wall (x = 2, |y| < 0.25).
ROOM_WITH_SLOT = [(-2, -2, 2, -2), (-2, 2, 2, 2), (-2, -2, -2, 2), (2, -2, 2, -0.25), (2, 0.25, 2, 2)]


def cast(walls, pose, n_beams=360, fov=2 * math.pi, max_range=MAX_RANGE):
    """Exact ray casting of a scan at pose (x, y, theta): inf where no wall is within range."""
    if fov >= 2 * math.pi - 1e-9:
        angles = -math.pi + np.arange(n_beams) * 2 * math.pi / n_beams
    else:
        angles = -fov / 2 + np.arange(n_beams) * fov / (n_beams - 1)
    ranges = segment_ranges(walls, pose, angles)
    ranges[ranges > max_range] = np.inf
    return ranges, angles


def drive(walls, waypoints, step=0.2):
    """(ranges, angles, max_range, pose) along straight legs, heading along each leg."""
    for (x0, y0), (x1, y1) in zip(waypoints, waypoints[1:]):
        n = max(1, int(round(math.dist((x0, y0), (x1, y1)) / step)))
        th = math.atan2(y1 - y0, x1 - x0)
        for k in range(n + 1):
            pose = (x0 + (x1 - x0) * k / n, y0 + (y1 - y0) * k / n, th)
            yield (*cast(walls, pose), MAX_RANGE, pose)


def directions_deg(scan_openings):
    return sorted(round(math.degrees(o.direction)) % 360 for o in scan_openings.openings)


def close(a, b, tol_deg):
    return math.degrees(angle_diff(a, b)) <= tol_deg


# --------------------------------------------------------------- one scan
def test_t_junction_has_three_openings_along_its_arms():
    ranges, angles = cast(T_JUNCTION, (0.0, 0.0, 0.0))
    view = find_openings(ranges, angles, MAX_RANGE)
    assert view.node_type is NodeType.III and view.free_beam_sum == 3 and view.circular
    assert directions_deg(view) == [0, 180, 270]  # the -x arm wraps around beam 0: one opening
    assert all(o.bounded and o.gap == pytest.approx(2.0, abs=0.05) for o in view.openings)
    assert view.location == pytest.approx((0.0, 0.0), abs=1e-6)


def test_directions_follow_the_walls_not_the_robot():
    """Off-centre and turned by 0.5 rad: directions in the robot frame turn by -0.5 rad,
    and the node is located at the true crossing (the origin) seen from the robot."""
    x, y, th = 0.3, -0.2, 0.5
    view = find_openings(*cast(T_JUNCTION, (x, y, th)), MAX_RANGE)
    world = sorted(round(math.degrees(o.direction + th)) % 360 for o in view.openings)
    assert world == [0, 180, 270]
    c, s = math.cos(th), math.sin(th)
    expect = (c * -x + s * -y, -s * -x + c * -y)
    assert view.location == pytest.approx(expect, abs=0.05)


def test_off_centre_in_a_corridor_the_bisector_is_skewed_but_the_direction_is_not():
    view = find_openings(*cast(STRAIGHT, (0.0, 0.6, 0.0)), MAX_RANGE)
    assert view.node_type is NodeType.II
    assert directions_deg(view) == [0, 180]
    assert any(not close(o.bisector, o.direction, 3.0) for o in view.openings)


def test_dead_end_is_type_one_and_an_l_corner_type_two():
    dead = find_openings(*cast(DEAD_END, (0.0, 0.0, 0.0)), MAX_RANGE)
    assert dead.node_type is NodeType.I and directions_deg(dead) == [0]
    corner = find_openings(*cast(L_CORNER, (0.0, 0.0, 0.0)), MAX_RANGE)
    assert corner.node_type is NodeType.II and directions_deg(corner) == [0, 90]
    assert corner.location == pytest.approx((0.0, 0.0), abs=1e-6)


def test_half_circle_scan_does_not_wrap_and_marks_an_edge_opening_unbounded():
    """A 180-degree scan (the paper's SICK) at the T facing +x: the stem at -90 degrees
    touches the scan's edge, so its direction is only the free beams' bisector."""
    view = find_openings(*cast(T_JUNCTION, (0.0, 0.0, 0.0), n_beams=181, fov=math.pi), MAX_RANGE)
    assert not view.circular and view.free_beam_sum == 2
    stem, ahead = view.openings
    assert ahead.bounded and close(ahead.direction, 0.0, 0.5)
    assert not stem.bounded and stem.gap == math.inf and stem.direction == stem.bisector


def test_narrow_runs_are_dropped_by_beam_count_and_by_gap():
    ranges, angles = cast(ROOM_WITH_SLOT, (0.0, 0.0, 0.0), max_range=MAX_RANGE)
    slot = find_openings(ranges, angles, MAX_RANGE)  # the 0.5 m slot lets 14 beams out
    assert slot.node_type is NodeType.I and close(slot.openings[0].direction, 0.0, 0.5)
    assert slot.openings[0].gap == pytest.approx(0.5, abs=0.1)  # + one beam step each side
    assert find_openings(ranges, angles, MAX_RANGE, FreeBeamConfig(min_gap_m=0.7)).node_type is NodeType.NONE
    assert find_openings(ranges, angles, MAX_RANGE, FreeBeamConfig(min_beams=20)).node_type is NodeType.NONE


def test_free_beams_are_readings_at_max_range_or_not_finite():
    angles = np.linspace(-1.0, 1.0, 9)
    ranges = np.array([1, 1, MAX_RANGE, np.inf, np.nan, 1, 1, 1, 1], dtype=float)
    view = find_openings(ranges, angles, MAX_RANGE)
    assert view.free_beams == 3 and view.free_beam_sum == 1
    assert (view.openings[0].first, view.openings[0].last) == (2, 4)


def test_runs_wrap_only_on_circular_scans():
    free = np.array([1, 1, 0, 0, 1, 0, 1], dtype=bool)
    assert free_runs(free, circular=False) == [(0, 2), (4, 1), (6, 1)]
    assert free_runs(free, circular=True) == [(4, 1), (6, 3)]


def test_bad_scans_are_rejected_with_a_message():
    with pytest.raises(ValueError, match="one length"):
        find_openings(np.ones(5), np.linspace(0, 1, 4), MAX_RANGE)
    with pytest.raises(ValueError, match="strictly increasing"):
        find_openings(np.ones(3), np.array([0.0, 0.2, 0.1]), MAX_RANGE)
    with pytest.raises(ValueError, match="max_range"):
        find_openings(np.ones(3), np.array([0.0, 0.1, 0.2]), 0.0)


# -------------------------------------------------------- node detection
def test_detector_fires_once_at_a_junction_and_not_mid_corridor():
    nodes = detect_nodes(drive(T_JUNCTION, [(-4.0, 0.0), (4.0, 0.0)]))
    assert len(nodes) == 1
    node = nodes[0]
    assert node.node_type is NodeType.III
    assert node.position == pytest.approx((0.0, 0.0), abs=0.1)
    assert sorted(round(math.degrees(d)) % 360 for d in node.directions) == [0, 180, 270]
    assert detect_nodes(drive(STRAIGHT, [(-4.0, 0.0), (4.0, 0.0)])) == []


def test_corner_is_type_two_and_the_dead_end_rule_drops_corridor_ends_in_range():
    """Along an L, Sum_t = 1 on both arms (the wall across the corner is within range):
    the paper's rule alone reports type I nodes there; dead_end_m keeps only the corner."""
    run = list(drive(L_CORNER, [(4.0, 0.0), (0.0, 0.0), (0.0, 4.0)]))
    plain = detect_nodes(run)
    assert [n.node_type for n in plain] == [NodeType.I, NodeType.II, NodeType.I]
    strict = detect_nodes(run, DetectorConfig(dead_end_m=1.5))
    assert [n.node_type for n in strict] == [NodeType.II]
    assert strict[0].position == pytest.approx((0.0, 0.0), abs=0.1)


def test_detector_finds_the_dead_end_at_the_end_of_the_run():
    nodes = detect_nodes(drive(DEAD_END, [(8.0, 0.0), (-0.5, 0.0)]), DetectorConfig(dead_end_m=1.5))
    assert [n.node_type for n in nodes] == [NodeType.I]
    assert close(nodes[0].directions[0], 0.0, 1.0)  # the way out
    assert nodes[0].pose[0] == pytest.approx(-0.5)  # taken where the end wall is nearest


def test_a_glitch_is_bridged_within_tolerance_and_splits_the_region_beyond_it():
    run = list(drive(T_JUNCTION, [(-1.0, 0.0), (1.0, 0.0)], step=0.1))  # Sum_t = 3 throughout
    blind = (np.full_like(run[0][0], 0.5), run[0][1], MAX_RANGE, run[0][3])  # enclosed: Sum_t = 0
    glitched = run[:10] + [blind] + run[10:]  # 21 + 1 scans
    assert len(detect_nodes(glitched, DetectorConfig(window=12, tolerance=1))) == 1
    assert detect_nodes(glitched, DetectorConfig(window=12, tolerance=0)) == []  # 10 + 11: too short
    detector = FreeBeamNodeDetector()
    for scan in glitched:
        detector.update(*scan)
    assert detector.sums.count(0) == 1 and detector.sums.count(3) == len(run)


def test_detector_rejects_bad_configuration_and_poses():
    with pytest.raises(ValueError, match="window"):
        FreeBeamNodeDetector(DetectorConfig(window=0))
    ranges, angles = cast(STRAIGHT, (0.0, 0.0, 0.0))
    with pytest.raises(ValueError, match="pose"):
        FreeBeamNodeDetector().update(ranges, angles, MAX_RANGE, (0.0, 0.0))


def test_a_trailing_glitch_is_not_lost_at_the_end_of_the_run():
    """With window 1 every steady stretch is a region, even a last scan still held back as
    a possible glitch when the run ends."""
    run = list(drive(T_JUNCTION, [(-1.0, 0.0), (1.0, 0.0)], step=0.1))  # Sum_t = 3
    dead = next(drive(DEAD_END, [(0.0, 0.0), (0.2, 0.0)]))  # Sum_t = 1
    nodes = detect_nodes(run + [dead], DetectorConfig(window=1, tolerance=1))
    assert [n.node_type for n in nodes] == [NodeType.III, NodeType.I]
