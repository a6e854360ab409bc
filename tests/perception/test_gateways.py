import math

import numpy as np

from perception.gateways import plan_gateways
from perception.grid_rays import GridFrame
from perception.lpm import FREE, OCCUPIED
from perception.skeleton import build_skeleton_graph

RES = 0.05


def _plan(free_rects, size=(200, 300)):
    """Occupancy grid, all wall except free rectangles given in cells (r0, c0, r1, c1)."""
    grid = np.full(size, OCCUPIED, dtype=np.uint8)
    for r0, c0, r1, c1 in free_rects:
        grid[r0:r1, c0:c1] = FREE
    return grid


def test_door_between_two_rooms_is_one_gateway_across_it():
    # two 4 x 4 m rooms, a 0.9 m door (18 cells) in the 0.2 m wall between them at col 100-104
    grid = _plan([(20, 20, 100, 100), (20, 104, 100, 184), (51, 100, 69, 104)])
    graph = build_skeleton_graph(grid, RES)
    gws = plan_gateways(graph, GridFrame((0.0, 0.0), RES))
    assert len(gws) == 1
    (ax, ay), (bx, by) = gws[0].ends
    mid = ((ax + bx) / 2, (ay + by) / 2)
    assert math.dist(mid, (102 * RES, 60 * RES)) < 0.3
    across = math.degrees(math.atan2(by - ay, bx - ax)) % 180
    assert abs(across - 90) < 20  # the line spans the door, perpendicular to the wall's gap axis
    assert 0.8 < math.dist((ax, ay), (bx, by)) < 1.1


def test_no_gateway_in_a_plain_room():
    graph = build_skeleton_graph(_plan([(20, 20, 100, 180)]), RES)
    assert plan_gateways(graph, GridFrame((0.0, 0.0), RES)) == []


def test_spurs_are_pruned_and_junctions_kept():
    # a + of 2 m corridors: one junction of degree 4 after pruning
    grid = _plan([(80, 20, 120, 280), (20, 130, 180, 170)], size=(200, 300))
    graph = build_skeleton_graph(grid, RES)
    degrees = sorted(graph.degree(n) for n in graph.nodes)
    assert degrees.count(4) == 1 and max(degrees) == 4
    assert all(d in (1, 4) for d in degrees)
