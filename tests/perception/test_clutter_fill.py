"""Clutter filled before the skeleton only when box-shaped (issue 13, session 9).

By hand: a 10 m x 10 m free room holding, away from its walls, a 0.6 m box
seen all round (its outline occupied, its inside unknown) and a 3 m wall seen
from both sides (a line of occupied cells, free on both sides: a room's front
seen through its door). Both are holes of less than 1.5 m2 in the free space.
By area alone (the wild-office setting of session 8) both are filled, and the
wall vanishes from the medial axis' world; with the box-shape rule the box is
filled and the wall is kept.
"""
from __future__ import annotations

import numpy as np

from perception.lpm import FREE, OCCUPIED, UNKNOWN
from perception.skeleton import SkeletonConfig, free_space

RES = 0.05


def _room() -> np.ndarray:
    occ = np.full((200, 200), FREE, dtype=np.int8)
    occ[:2, :] = occ[-2:, :] = occ[:, :2] = occ[:, -2:] = OCCUPIED
    occ[40:52, 40:52] = UNKNOWN                       # the box: 0.6 m, its inside unseen
    occ[40:52, 40] = occ[40:52, 51] = occ[40, 40:52] = occ[51, 40:52] = OCCUPIED
    occ[120, 60:120] = OCCUPIED                       # the wall: 3 m, one cell thick
    return occ


def _kept(config: SkeletonConfig) -> tuple[bool, bool]:
    """Whether the box and the wall are still obstacles after the fill."""
    _, occupied, _, _ = free_space(_room(), RES, config)
    return bool(occupied[40:52, 40:52].any()), bool(occupied[120, 60:120].any())


def test_the_default_fills_neither() -> None:
    assert _kept(SkeletonConfig()) == (True, True)


def test_area_alone_fills_the_wall_too() -> None:
    assert _kept(SkeletonConfig(obstacle_fill_m2=1.5)) == (False, False)


def test_the_box_rule_fills_the_box_and_keeps_the_wall() -> None:
    config = SkeletonConfig(obstacle_fill_m2=1.5, obstacle_min_side_m=0.25, obstacle_max_side_m=1.5)
    assert _kept(config) == (False, True)


def test_a_box_longer_than_the_cap_is_kept() -> None:
    config = SkeletonConfig(obstacle_fill_m2=1.5, obstacle_min_side_m=0.25, obstacle_max_side_m=0.5)
    assert _kept(config) == (True, True)
