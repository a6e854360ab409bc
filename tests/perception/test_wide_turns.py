"""The corner rule measured over a corridor's width (issue 13, session 11):
``PlaceCoreConfig.turn_window_per_width`` and the robot's ``TURN_DEG``.

Hand-drawn bent corridors (occupancy grids drawn with OpenCV, no scans): two
straight arms 6 m long meeting at the origin, the second turned by a given
angle from straight on. The medial axis rounds the corner over about the
corridor's width, so perception's fixed 1.2 m window measures a 63-degree
corner of a 3 m corridor at about 46 degrees, below its 50 (no place: develop
``wild-office:4:12001:3`` stopped at the start); over one width either side
it measures 55-56 degrees in corridors 1.2 to 4 m wide.
"""
from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from bridge.agents.seeing import TURN_DEG, turn_cores
from perception.grid_rays import GridFrame
from perception.lpm import FREE, OCCUPIED
from perception.places import PlaceCoreConfig, find_place_cores
from perception.skeleton import SkeletonConfig, build_skeleton_graph

RES = 0.05
SIZE_M = 16.0
FRAME = GridFrame((-SIZE_M / 2, -SIZE_M / 2), RES)


def _bent_corridor(width_m: float, turn_deg: float, arm_m: float = 6.0) -> np.ndarray:
    """Occupancy of a corridor ``width_m`` wide arriving along +x at the origin and
    leaving it turned by ``turn_deg`` (walls one cell thick, unknown beyond)."""
    n = int(SIZE_M / RES)
    c = n // 2
    ends = [(c - int(arm_m / RES), c),
            (c + int(arm_m / RES * math.cos(math.radians(turn_deg))),
             c + int(arm_m / RES * math.sin(math.radians(turn_deg))))]
    wall = np.zeros((n, n), np.uint8)
    free = np.zeros((n, n), np.uint8)
    inner = int(round(width_m / RES))
    for end in ends:
        cv2.line(wall, (c, c), end, 1, thickness=inner + 4)
        cv2.line(free, (c, c), end, 1, thickness=inner)
    cv2.circle(wall, (c, c), inner // 2 + 2, 1, -1)
    cv2.circle(free, (c, c), inner // 2, 1, -1)
    occ = np.zeros((n, n), np.uint8)
    occ[wall > 0] = OCCUPIED
    occ[free > 0] = FREE
    return occ


def _turns(width_m: float, turn_deg: float, cores: PlaceCoreConfig) -> list[tuple[float, float]]:
    """Where the corner rule ``cores`` finds a turn place on the bent corridor."""
    graph = build_skeleton_graph(_bent_corridor(width_m, turn_deg), RES, SkeletonConfig())
    return [c.xy for c in find_place_cores(graph, FRAME, cores) if c.kind == "turn"]


ROBOT = turn_cores(PlaceCoreConfig(deadend_ahead=True))


@pytest.mark.parametrize("width_m", [2.4, 3.0, 4.0])
def test_a_63_degree_corner_of_a_wide_corridor_is_missed_by_the_fixed_window(width_m: float) -> None:
    assert _turns(width_m, 63.0, PlaceCoreConfig()) == []


@pytest.mark.parametrize("width_m,turn_deg", [(1.2, 45.0), (3.0, 45.0), (4.0, 45.0), (2.4, 63.0),
                                              (3.0, 63.0), (4.0, 90.0), (2.0, 90.0)])
def test_a_corner_of_40_degrees_or_more_is_one_place_at_the_bend(width_m: float, turn_deg: float) -> None:
    turns = _turns(width_m, turn_deg, ROBOT)
    assert len(turns) == 1
    # the bend of the medial axis lies within a corridor's width of the corner point
    assert math.dist(turns[0], (0.0, 0.0)) < width_m


@pytest.mark.parametrize("width_m", [1.2, 2.4, 4.0])
def test_a_path_bending_15_degrees_through_a_place_is_no_corner(width_m: float) -> None:
    # the ground truth's pairing band (sim.wildoffice.PAIR_DEG): one path continuing
    assert _turns(width_m, 15.0, ROBOT) == []


def test_the_window_is_never_shorter_than_the_fixed_one() -> None:
    # a 1.2 m corridor's width (1.2 m) gives the fixed window: the same places either way
    narrow = PlaceCoreConfig(turn_deg=TURN_DEG)
    assert _turns(1.2, 45.0, narrow) == _turns(1.2, 45.0, narrow._replace(turn_window_per_width=1.0))
    # and the default (0) is the fixed window whatever the width
    assert _turns(3.0, 90.0, PlaceCoreConfig()) == _turns(3.0, 90.0, PlaceCoreConfig(turn_window_per_width=0.0))
    assert len(_turns(3.0, 90.0, PlaceCoreConfig())) == 1


def _dead_end(width_m: float, skew_deg: float) -> np.ndarray:
    """Occupancy of a corridor ``width_m`` wide along +x from x = -6 m, ending at a wall
    through the origin turned ``skew_deg`` from square to it."""
    n = int(SIZE_M / RES)
    rows, cols = np.mgrid[0:n, 0:n]
    x = (cols + 0.5) * RES + FRAME.origin[0]
    y = (rows + 0.5) * RES + FRAME.origin[1]
    # beyond the end wall: the side of the line through the origin at 90 deg + skew
    ahead = x * math.cos(math.radians(skew_deg)) + y * math.sin(math.radians(skew_deg)) > 0.0
    inside = (np.abs(y) < width_m / 2) & (x > -6.0) & ~ahead
    wall = (np.abs(y) < width_m / 2 + 2 * RES) & (x > -6.0) & ~inside   # open to the west
    wall &= (x * math.cos(math.radians(skew_deg)) + y * math.sin(math.radians(skew_deg))) < 2 * RES
    occ = np.zeros((n, n), np.uint8)
    occ[wall] = OCCUPIED
    occ[inside] = FREE
    return occ


def _dead_end_cores(width_m: float, skew_deg: float, cores: PlaceCoreConfig):
    graph = build_skeleton_graph(_dead_end(width_m, skew_deg), RES, SkeletonConfig())
    found = [c for c in find_place_cores(graph, FRAME, cores) if c.kind == "deadend"]
    return [(c.xy, graph.node_clearance(c.node)) for c in found]


def test_a_skewed_end_wall_puts_the_dead_end_in_a_corner_and_the_plateau_rule_moves_it_out() -> None:
    # 3.5 m corridor, end wall 30 degrees off square: the axis ends in the acute corner
    (old_xy, old_clear), = _dead_end_cores(3.5, 30.0, PlaceCoreConfig(deadend_ahead=True))
    assert old_clear < 0.5
    (new_xy, new_clear), = _dead_end_cores(3.5, 30.0, ROBOT)
    # moved to where the clearance is the corridor's half-width (1.75 m), on the corridor's axis
    assert new_clear > 0.9 * 1.75 - 0.1
    assert abs(new_xy[1]) < 0.5 and -4.0 < new_xy[0] < 0.0


@pytest.mark.parametrize("width_m", [1.6, 2.4, 3.5])
def test_a_square_end_wall_keeps_its_dead_end_where_it_was(width_m: float) -> None:
    old = _dead_end_cores(width_m, 0.0, PlaceCoreConfig(deadend_ahead=True))
    assert len(old) == 1
    assert _dead_end_cores(width_m, 0.0, ROBOT) == old
