"""``StarConfig.wide_band_m`` (issue 13, session 10): the wide law band asked only
where the narrow one finds no wall; every law the narrow band names is kept. Since
session 12 also for an inward projection: a 3-5 m corridor's dead end, whose end wall
stands beyond the narrow band's reach of the side walls, reads ``deadend``, not ``none``."""
from __future__ import annotations

import numpy as np

from perception.gateways import Gateway
from perception.grid_rays import GridFrame
from perception.lawband import WIDE_LAW_OPEN_M, WIDE_LAW_WALL_M
from perception.lpm import FREE, OCCUPIED, UNKNOWN
from perception.skeleton import SkeletonConfig, build_skeleton_graph
from perception.star import DEADEND, LEFTWALL, MIDLINE, NONE, StarConfig, control_law, project_inward

RES = 0.05
FRAME = GridFrame((-2.0, -5.0), RES)
WIDE = (WIDE_LAW_WALL_M, WIDE_LAW_OPEN_M)


def _law(left_m: float, right_m: float, config: StarConfig) -> str:
    """The law leaving along +x from (0, 0) between walls ``left_m`` above and
    ``right_m`` below the axis (x from -2 to 8 m)."""
    occ = np.zeros((200, 200), bool)
    for y in (left_m, -right_m):
        occ[int(round((y - FRAME.origin[1]) / RES - 0.5)), :] = True
    gw = Gateway((0.0, 0.0), ((0.0, left_m), (0.0, -right_m)), 0.0, min(left_m, right_m), True, 0, 0)
    return control_law(occ, FRAME, gw, 0.0, config)


def test_a_four_metre_corridor_is_none_narrow_and_midline_wider() -> None:
    assert _law(2.0, 2.0, StarConfig()) == NONE
    assert _law(2.0, 2.0, StarConfig(wide_band_m=WIDE)) == MIDLINE


def test_a_law_the_narrow_band_names_is_kept() -> None:
    # a wall 1 m to the left and one 2.7 m to the right: leftwall by the narrow band;
    # the wide band alone (law_open_m 3.0) calls it midline; wider keeps leftwall
    assert _law(1.0, 2.7, StarConfig()) == LEFTWALL
    assert _law(1.0, 2.7, StarConfig(law_wall_m=WIDE[0], law_open_m=WIDE[1])) == MIDLINE
    assert _law(1.0, 2.7, StarConfig(wide_band_m=WIDE)) == LEFTWALL


def _dead_end_projection(width_m: float, config: StarConfig) -> str:
    """The inward law of a gateway 3 m before the square end wall (x = 0) of a corridor
    ``width_m`` wide running along x (hand-drawn tri-state grid, walls seen)."""
    frame = GridFrame((-8.0, -8.0), RES)
    occ = np.full((320, 320), UNKNOWN, np.uint8)
    rows = slice(int((-width_m / 2 - 0.1 + 8.0) / RES), int((width_m / 2 + 0.1 + 8.0) / RES))
    occ[rows, int(0.5 / RES):int(8.1 / RES)] = OCCUPIED
    occ[int((-width_m / 2 + 8.0) / RES):int((width_m / 2 + 8.0) / RES), int(0.5 / RES):int(8.0 / RES)] = FREE
    graph = build_skeleton_graph(occ, RES, SkeletonConfig())
    half = width_m / 2
    gw = Gateway((-3.0, 0.0), ((-3.0, half), (-3.0, -half)), np.pi, half, True, 0, 0)
    return project_inward(graph, frame, gw, [], config)[1]


def test_a_four_metre_dead_end_is_none_narrow_and_deadend_wider() -> None:
    # the end wall stands 2 m from either side wall: beyond the narrow band's 1.5 m
    assert _dead_end_projection(4.0, StarConfig()) == NONE
    assert _dead_end_projection(4.0, StarConfig(wide_band_m=WIDE)) == DEADEND


def test_a_comfort_band_dead_end_reads_alike_narrow_and_wider() -> None:
    for width in (1.6, 2.4):
        assert _dead_end_projection(width, StarConfig()) == DEADEND
        assert _dead_end_projection(width, StarConfig(wide_band_m=WIDE)) == DEADEND
