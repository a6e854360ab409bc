"""Frontier along a wall seen in bits (SkeletonConfig.frontier_wall_m, issue 13).

A hall's far wall that the scans met at a grazing angle is seen as scattered
occupied cells with unseen cells between and behind them; the free cells next
to those unseen cells made a frontier 2 m long (``random-office:5:3003``, a
development world: a false fragment out of the hall's corner). A frontier
piece wholly within ``frontier_wall_m`` of seen walls is no frontier; an
opening into unexplored space, a gateway wide, still is.
"""
from __future__ import annotations

import numpy as np

from perception.lpm import FREE, OCCUPIED, UNKNOWN
from perception.skeleton import SkeletonConfig, build_skeleton_graph

RES = 0.05


def _room(top: str) -> np.ndarray:
    """A 6 m x 4 m free room (cells 20-139 x 20-99) walled all round but for
    3 m of its top wall (row 100): seen in ``"bits"`` (one cell in ten seen
    0.25 m behind the free space, unseen cells between), or a 1.2 m
    ``"opening"`` into unknown space (the rest of the wall seen)."""
    grid = np.full((140, 160), UNKNOWN, dtype=np.uint8)
    grid[20:100, 20:140] = FREE
    grid[19, 19:141] = grid[19:101, 19] = grid[19:101, 140] = OCCUPIED
    grid[100, 19:141] = OCCUPIED
    if top == "bits":
        grid[100, 40:100] = FREE
        grid[105, 40:100:10] = OCCUPIED
    else:
        grid[100, 60:84] = FREE          # 24 cells: 1.2 m
    return grid


def _frontier_cells(grid: np.ndarray, wall_m: float) -> int:
    graph = build_skeleton_graph(grid, RES, SkeletonConfig(min_frontier_m=1.0, frontier_wall_m=wall_m))
    return int(graph.frontier[90:, :].sum())


def test_a_wall_seen_in_bits_is_no_frontier() -> None:
    assert _frontier_cells(_room("bits"), 0.0) > 40          # the old rule: a 3 m frontier
    assert _frontier_cells(_room("bits"), 0.4) == 0


def test_an_opening_a_gateway_wide_is_still_a_frontier() -> None:
    assert _frontier_cells(_room("opening"), 0.4) == _frontier_cells(_room("opening"), 0.0) >= 20


def test_the_default_keeps_the_old_frontier() -> None:
    assert SkeletonConfig().frontier_wall_m == 0.0
