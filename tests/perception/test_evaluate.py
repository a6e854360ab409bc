import math
from pathlib import Path

import pytest

from perception.evaluate import (
    Line,
    cluster_points,
    detected_lines,
    ground_truth_lines,
    load_truth,
    match_lines,
    plan_occupancy,
)

#: The shared floor plans: ``../shared`` relative to the project root.
ROOMS = Path(__file__).resolve().parents[2].parent / "shared" / "data" / "rooms"


def test_match_lines_needs_distance_and_direction():
    truth = [Line((0.0, 0.0), 0.0), Line((5.0, 0.0), math.pi / 2)]
    det = [Line((0.1, 0.1), math.radians(175)), Line((5.0, 0.2), 0.0), Line((9.0, 9.0), 0.0)]
    assert match_lines(det, truth) == 1  # the second is at the right place, but across


def test_match_lines_is_one_to_one():
    truth = [Line((0.0, 0.0), 0.0)]
    assert match_lines([Line((0.0, 0.1), 0.0), Line((0.1, 0.0), 0.0)], truth) == 1


def test_cluster_points():
    clusters = cluster_points([(0, 0), (1, 0), (5, 5), (5.5, 5)], 1.5)
    assert [len(c) for c in clusters] == [2, 2] and clusters[1][0] == (5, 5)


def test_truth_fixture_has_eight_points_per_log():
    truth = load_truth()
    for log in ("intel", "freiburg", "csail"):
        assert len(truth[log]) >= 8


@pytest.mark.skipif(not ROOMS.exists(), reason="shared floor plans not available")
def test_gateways_on_a_real_floor_plan():
    plan = ROOMS / "Freiburg52_scan.png"
    truth = ground_truth_lines(plan, ROOMS / "Freiburg52_scan_gt_segmentation.png")
    det = detected_lines(plan_occupancy(plan))
    matched = match_lines(det, truth)
    assert len(truth) >= 8
    assert matched >= 0.7 * len(truth) and matched >= 0.7 * len(det)
