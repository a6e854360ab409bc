"""Issue 13, session 7: a map that keeps apart two visits that stood at one
spot with one star says it may have missed a revisit instead of "done"
(``bridge/agents/revisit.py``)."""
from __future__ import annotations

import math
from types import SimpleNamespace

from bridge.abduce.topomap import Result, Segment, TopoMap, path_classes
from bridge.agents.explore import stop_reason
from bridge.agents.navigation import STOP_DONE
from bridge.agents.revisit import STOP_MISSED_REVISIT, missed_revisits, same_star


def _star(degrees: list[float], laws: list[str]):
    """A star of dstates at these headings (clockwise order), these laws."""
    return SimpleNamespace(dstates=tuple(SimpleNamespace(heading_rad=math.radians(h), law=law)
                                         for h, law in zip(degrees, laws)))


CORNER = ["deadend", "midline", "midline", "deadend"]     # an L corner read as in around-the-block
L_AT = _star([100, 10, -80, -170], CORNER)


def test_same_star_allows_a_renumbering_and_small_drift_only() -> None:
    renumbered = _star([-80, -170, 100, 10], CORNER[2:] + CORNER[:2])
    assert same_star(L_AT, _star([112, 22, -68, -158], CORNER))       # 12 degrees of drift
    assert same_star(L_AT, renumbered)
    assert not same_star(L_AT, _star([140, 50, -40, -130], CORNER))   # 40 degrees off
    assert not same_star(L_AT, _star([100, 10, -80, -170], ["midline"] * 4))
    assert not same_star(L_AT, _star([100, -80], ["deadend", "midline"]))


def _visit(v: int, xy: tuple[float, float], star=L_AT):
    return SimpleNamespace(visit=v, star=star, center=xy)


def test_two_places_at_one_spot_with_one_star_are_a_missed_revisit() -> None:
    visits = [_visit(0, (0.0, 0.0)), _visit(1, (14.0, 0.0)), _visit(2, (0.6, -0.4))]
    assert missed_revisits(visits, {0: 0, 1: 1, 2: 2}) == [(0, 2)]
    assert missed_revisits(visits, {0: 0, 1: 1, 2: 0}) == []          # the map folded it
    far = visits[:2] + [_visit(2, (2.5, 0.0))]
    assert missed_revisits(far, {0: 0, 1: 1, 2: 2}) == []             # beyond NEAR_M
    other = visits[:2] + [_visit(2, (0.6, -0.4), _star([100, -80], ["deadend", "midline"]))]
    assert missed_revisits(other, {0: 0, 1: 1, 2: 2}) == []           # another star


def _corridor() -> TopoMap:
    """Two dead ends joined by a corridor, both ends explored: a complete map."""
    stars = {0: ("midline", "deadend"), 1: ("midline", "deadend")}
    reverses = {(p, i): 1 - i for p in stars for i in range(2)}
    segs = (Segment(0, 0, 1, 0), Segment(1, 0, 0, 0))
    return TopoMap(place_of={0: 0, 1: 1}, rotation={0: 0, 1: 0}, segments=segs,
                   paths=path_classes(stars, reverses, segs), stars=stars, reverses=reverses)


def test_a_complete_map_with_a_missed_revisit_is_not_done() -> None:
    topo = _corridor()
    end = _star([0, 180], ["midline", "deadend"])
    result = Result(map=topo, unique=True, optimal=[topo])
    apart = [_visit(0, (0.0, 0.0), end), _visit(1, (0.5, 0.0), end)]   # two places, one spot
    assert stop_reason(result, topo, [_visit(0, (0.0, 0.0), end), _visit(1, (9.0, 0.0), end)]) == STOP_DONE
    reason = stop_reason(result, topo, apart)
    assert reason.startswith(STOP_MISSED_REVISIT) and "0 and 1" in reason
    assert not reason.startswith(STOP_DONE)
