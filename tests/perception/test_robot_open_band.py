"""The simulated robot's open side (``perception.lawband.ROBOT_LAW_OPEN_M``, issue 13,
session 14): its star names a fragment ``leftwall`` / ``rightwall`` only when the other
side has no wall within 3 m (the truth's and the law follower's open range), so a
corridor whose far wall stands near 2 m no longer reads a wall law at one visit and
``midline`` at the next. Log replay keeps the 2 m band."""
from __future__ import annotations

import numpy as np
import pytest

from bridge.agents import seeing
from perception import lawband
from perception.gateways import Gateway
from perception.grid_rays import GridFrame
from perception.star import LEFTWALL, MIDLINE, NONE, RIGHTWALL, StarConfig, control_law
from sim.laws import BUILDING_BAND, law_from_support

RES = 0.05
FRAME = GridFrame((-2.0, -5.0), RES)


def _law(left_m: float | None, right_m: float | None, config: StarConfig) -> str:
    """The law leaving along +x from (0, 0) with a wall ``left_m`` above and one
    ``right_m`` below the axis (None: no wall on that side)."""
    occ = np.zeros((200, 200), bool)
    for y in (left_m, None if right_m is None else -right_m):
        if y is not None:
            occ[int(round((y - FRAME.origin[1]) / RES - 0.5)), :] = True
    half = min((v for v in (left_m, right_m) if v is not None), default=1.0)
    gw = Gateway((0.0, 0.0), ((0.0, half), (0.0, -half)), 0.0, half, True, 0, 0)
    return control_law(occ, FRAME, gw, 0.0, config)


def _truth(left_m: float | None, right_m: float | None) -> str:
    """The ground truth's law for the same walls (sim.laws, the building band)."""
    axis = np.arange(1.0, 10.0, 0.25)
    side = (lambda v: np.full(axis.shape, np.inf if v is None else v))
    return law_from_support(np.inf, axis, side(left_m), side(right_m), BUILDING_BAND)


def test_the_robot_star_uses_the_truths_open_side() -> None:
    assert seeing.star_config().star.law_open_m == lawband.ROBOT_LAW_OPEN_M == BUILDING_BAND.open_m
    assert StarConfig().law_open_m == lawband.LAW_OPEN_M == 2.0   # replay's default unchanged


@pytest.mark.parametrize("far_m", [1.9, 2.1, 2.4, 2.9])
def test_a_far_wall_within_three_metres_is_midline_as_the_truth_says(far_m: float) -> None:
    robot = seeing.star_config().star
    assert _truth(1.0, far_m) == MIDLINE
    assert _law(1.0, far_m, robot) == MIDLINE
    assert _law(far_m, 1.0, robot) == MIDLINE
    if far_m > 2.0:   # session 13's band named it a wall law: the two-way reading
        assert _law(1.0, far_m, StarConfig()) == LEFTWALL


def test_an_open_side_keeps_its_wall_law_and_no_wall_is_none() -> None:
    robot = seeing.star_config().star
    for left, right, law in ((1.0, None, LEFTWALL), (None, 1.0, RIGHTWALL), (1.0, 3.5, LEFTWALL)):
        assert _law(left, right, robot) == law == _truth(left, right)
    assert _law(None, None, robot) == NONE


def test_the_switch_off_gives_the_narrow_open_side(monkeypatch) -> None:
    # the open side alone: without the wild-office settings (on during session 15, off again; whose
    # ``walls`` rule names this 2.4 m far wall midline by the wide band)
    monkeypatch.setattr(seeing, "WIDE", frozenset())
    monkeypatch.setattr(lawband, "ROBOT_LAW_OPEN_M", None)
    assert seeing.star_config().star.law_open_m == lawband.LAW_OPEN_M
    assert _law(1.0, 2.4, seeing.star_config().star) == LEFTWALL
