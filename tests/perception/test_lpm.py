import math

import numpy as np
import pytest

from perception.lpm import FREE, OCCUPIED, UNKNOWN, LocalPerceptualModel, LpmConfig, LpmError, Pose, make_scan
from tests.perception.synthetic import corridor_straight


def test_single_beam_marks_free_then_occupied():
    lpm = LocalPerceptualModel((0.0, 0.0))
    for _ in range(3):
        lpm.update(make_scan([2.0], [0.0], 10.0), Pose(0.0, 0.0, 0.0))
    occ = lpm.occupancy()
    end = lpm.world_to_cell((2.0, 0.0))
    mid = lpm.world_to_cell((1.0, 0.0))
    beyond = lpm.world_to_cell((2.5, 0.0))
    assert occ[tuple(end)] == OCCUPIED
    assert occ[tuple(mid)] == FREE
    assert occ[tuple(beyond)] == UNKNOWN


def test_no_return_marks_free_but_nothing_occupied():
    lpm = LocalPerceptualModel((0.0, 0.0))
    lpm.update(make_scan([10.0, np.inf], [0.0, math.pi / 2], 10.0), Pose(0.0, 0.0, 0.0))
    occ = lpm.occupancy()
    assert not (occ == OCCUPIED).any()
    assert occ[tuple(lpm.world_to_cell((4.0, 0.0)))] == FREE
    assert occ[tuple(lpm.world_to_cell((0.0, 4.0)))] == FREE


def test_pose_heading_rotates_beams():
    lpm = LocalPerceptualModel((0.0, 0.0))
    lpm.update(make_scan([3.0], [0.0], 10.0), Pose(1.0, 0.0, math.pi / 2))
    assert lpm.occupancy()[tuple(lpm.world_to_cell((1.0, 3.0)))] == OCCUPIED


def test_recenter_keeps_cells_in_world_frame():
    lpm = LocalPerceptualModel((0.0, 0.0))
    lpm.update(make_scan([2.0], [0.0], 10.0), Pose(0.0, 0.0, 0.0))
    before = lpm.log_odds[tuple(lpm.world_to_cell((2.0, 0.0)))]
    lpm.recenter((1.3, -0.7))
    assert lpm.log_odds[tuple(lpm.world_to_cell((2.0, 0.0)))] == pytest.approx(before)
    lpm.recenter((100.0, 0.0))
    assert not lpm.log_odds.any()


def test_corridor_scan_sees_both_walls():
    world = corridor_straight()
    lpm = LocalPerceptualModel((0.0, 0.0))
    pose = Pose(0.0, 0.0, 0.0)
    lpm.update(world.scan(pose), pose)
    occ = lpm.occupancy()
    col = lpm.world_to_cell((0.0, 0.0))[1]
    column = occ[:, col]
    rows_occ = np.nonzero(column == OCCUPIED)[0]
    ys = lpm.origin[1] + (rows_occ + 0.5) * lpm.config.resolution_m    # the cells' centres
    assert ys.min() == pytest.approx(-1.0, abs=0.1) and ys.max() == pytest.approx(1.0, abs=0.1)


def test_bad_input_is_reported():
    with pytest.raises(LpmError):
        make_scan([1.0, 2.0], [0.0], 10.0)
    with pytest.raises(LpmError):
        make_scan([1.0], [0.0], -1.0)
    lpm = LocalPerceptualModel((0.0, 0.0))
    with pytest.raises(LpmError):
        lpm.update(make_scan([1.0], [0.0], 5.0), Pose(float("nan"), 0.0, 0.0))
    with pytest.raises(LpmError):
        LocalPerceptualModel((0, 0), LpmConfig(size_m=1.0, resolution_m=2.0))


def test_config_sets_grid_size():
    lpm = LocalPerceptualModel((0.0, 0.0), LpmConfig(size_m=6.0, resolution_m=0.1))
    assert lpm.log_odds.shape == (60, 60)
