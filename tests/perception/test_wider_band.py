"""``StarConfig.wide_band_m`` (issue 13, session 10): the wide law band asked only
where the narrow one finds no wall; every law the narrow band names is kept."""
from __future__ import annotations

import numpy as np

from perception.gateways import Gateway
from perception.grid_rays import GridFrame
from perception.lawband import WIDE_LAW_OPEN_M, WIDE_LAW_WALL_M
from perception.star import LEFTWALL, MIDLINE, NONE, StarConfig, control_law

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
