"""World files (JSON), ROS map_server maps, and the pymunk space."""
import json
import math
import os

import numpy as np
import pytest

from sim.geometry import Pose, cast_rays
from sim.robot import Robot
from sim.world import World, grid_walls, read_map_yaml
from sim.worlds import load

#: The shared ROS maps: ``../shared`` relative to the project root.
MAPS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared", "data", "maps")
DATA = os.path.join(os.path.dirname(__file__), "data")


def test_json_round_trip(tmp_path):
    world = load("tmaze")
    path = tmp_path / "t.json"
    world.save(str(path))
    again = World.load(str(path))
    assert again.name == "tmaze"
    assert np.allclose(again.walls, world.walls)
    assert again.start == pytest.approx(world.start)
    assert again.truth == world.truth


def test_json_shapes_walls_polylines_polygons_free(tmp_path):
    doc = {"name": "shapes", "start": [1, 1],
           "walls": [[0, 0, 1, 0]],
           "polylines": [[[0, 0], [0, 1], [0, 2]]],
           "polygons": [[[3, 3], [4, 3], [4, 4], [3, 4]]],
           "free": [[[10, 0], [14, 0], [14, 2], [10, 2]], [[11, 1], [13, 1], [13, 6], [11, 6]]]}
    path = tmp_path / "s.json"
    path.write_text(json.dumps(doc))
    w = World.load(str(path))
    assert w.start == Pose(1.0, 1.0, 0.0)
    assert len(w.walls) == 1 + 2 + 4 + 8        # union of two overlapping rectangles: 8 edges
    assert w.truth is None


def test_grid_walls_merge_runs_of_cells():
    occ = np.zeros((4, 5), dtype=bool)
    occ[1, 1:4] = True                          # one row run of three cells
    walls = grid_walls(occ, 0.5, 10.0, 20.0)
    assert len(walls) == 4                      # top, bottom, left, right: runs merged
    xs, ys = walls[:, [0, 2]], walls[:, [1, 3]]
    assert xs.min() == pytest.approx(10.5) and xs.max() == pytest.approx(12.0)
    # row 1 of 4 (from the top) spans y in [20 + 2 * 0.5, 20 + 3 * 0.5]
    assert ys.min() == pytest.approx(21.0) and ys.max() == pytest.approx(21.5)


def test_ros_map_brsu_lab_loads_as_a_closed_world():
    w = World.from_ros_map(os.path.join(DATA, "brsu-c069", "map.yaml"))
    meta = read_map_yaml(os.path.join(DATA, "brsu-c069", "map.yaml"))
    assert meta["resolution"] == pytest.approx(0.05) and meta["origin"][:2] == [-8.0, -8.0]
    assert len(w.walls) > 100
    x0, y0, x1, y1 = w.bounds
    assert x0 >= -8.0 - 1e-9 and y0 >= -8.0 - 1e-9
    assert x1 <= -8.0 + 576 * 0.05 + 1e-9 and y1 <= -8.0 + 544 * 0.05 + 1e-9
    assert w.is_free(w.start.x, w.start.y, 0.25)
    rays = cast_rays(w.start[:2], np.linspace(-math.pi, math.pi, 72, endpoint=False), w.walls)
    assert np.all(np.isfinite(rays)) and rays.max() < 15.0


@pytest.mark.skipif(not os.path.exists(MAPS), reason="shared maps not present")
def test_ros_map_willow_loads_and_a_robot_can_drive_in_it():
    w = load(os.path.join(MAPS, "willow-2010-02-18-0.10.yaml"))
    assert w.is_free(w.start.x, w.start.y, 0.25)
    robot = Robot(w, seed=0)
    for _ in range(30):
        robot.step(0.5, 0.2)
    assert np.isfinite(robot.scan.ranges).sum() > 100
    assert w.clearance(robot.pose.x, robot.pose.y) >= robot.radius - 0.02


def test_unknown_cells_can_be_left_open():
    path = os.path.join(DATA, "brsu-c069", "map.yaml")
    walls_all = World.from_ros_map(path).walls
    walls_occ = World.from_ros_map(path, unknown_is_wall=False).walls
    assert len(walls_occ) != len(walls_all)


def test_unknown_world_name_is_an_error():
    with pytest.raises(KeyError):
        load("no-such-world")
