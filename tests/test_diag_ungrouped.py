"""benchmarks/diag_ungrouped.py: the class given to two visits of one true place kept apart."""
from __future__ import annotations

from benchmarks.diag_ungrouped import pair_class, star_class
from bridge.abduce.constants import DEFAULT_CONSTS

CONSTS = {**DEFAULT_CONSTS, "head_tol": 30, "head_drift": 10, "pos_far": 400, "pos_drift": 10}
T_JUNCTION = [("midline", 2, 0), ("deadend", None, 90), ("midline", 0, 180)]
ALONG = {0: (0, 0, 0), 1: (0, 1, 1000)}          # one travel, 10 m apart along the route


def classify(a, b, where=None):
    stars = {0: a, 1: b}
    return pair_class(stars, ALONG, where or {0: (0, 0), 1: (300, 0)}, CONSTS, 0, 1)


def test_arms_differ_when_the_stars_have_other_sizes():
    corridor_turn = [("midline", 1, 0), ("midline", 0, 90)]
    assert classify(T_JUNCTION, corridor_turn) == "arms differ"


def test_laws_differ_when_no_rotation_maps_the_laws():
    through = [("midline", 2, 0), ("midline", None, 90), ("midline", 0, 180)]
    assert classify(T_JUNCTION, through) == "laws differ"


def test_angles_differ_when_a_radial_angle_is_far_off():
    bent = [("midline", 2, 0), ("deadend", None, 150), ("midline", 0, 180)]
    assert star_class({0: T_JUNCTION, 1: bent}, ALONG, CONSTS, 0, 1) == "angles differ"


def test_agreeing_stars_kept_apart_by_positions_or_by_the_abducer():
    turned = [("midline", 2, 5), ("deadend", None, 95), ("midline", 0, 185)]
    assert classify(T_JUNCTION, turned, {0: (0, 0), 1: (900, 0)}) == "positions"   # 9 m > 4 m + 1 % of 10 m
    assert classify(T_JUNCTION, turned) == "abducer preferred apart"          # 3 m: neither P1 nor P2


def test_visits_that_stood_close_are_the_abducers_whatever_their_stars():
    corridor_turn = [("midline", 1, 0), ("midline", 0, 90)]
    assert classify(T_JUNCTION, corridor_turn, {0: (0, 0), 1: (100, 0)}) == "close: kept apart"   # P2: 1 m + 10 cm
    far_along = {0: (0, 0, 0), 1: (0, 9, 50000)}                    # 500 m of path: 5 m of drift allowed
    stars = {0: T_JUNCTION, 1: corridor_turn}
    assert pair_class(stars, far_along, {0: (0, 0), 1: (100, 0)}, CONSTS, 0, 1) == "arms differ"
    assert pair_class(stars, far_along, {0: (0, 0), 1: (100, 0)}, CONSTS, 0, 1, {(0, 1)}) == "close: kept apart"  # P4
