"""The travel budget and the travel length of a segment (issue 13, session 5).

A budget ends an exploration only by what the robot knows (its preferred
map), and a run it ends says so; a travel's length leaves out the
excursions of false stops, so two travels of one segment agree in length.
The worlds are development-set random offices (seeds 3001 and up), never the
held-out lists of ``benchmarks/bench_heldout.py``.
"""
from __future__ import annotations

from collections import namedtuple

import pytest

from bridge.abduce.topomap import Segment, TopoMap
from bridge.agents.explore import explore_world
from bridge.agents.navigation import STOP_DONE, TRAVELS_PER_EDGE, budget_reason, travel_budget, unexplored
from bridge.agents.robot import centre_to_centre, without_detours
from sim.worlds import load

P = namedtuple("P", "x y")


def _corridor_map() -> TopoMap:
    """Place 0 (a dead end) joined to place 1, a T entered facing its wall
    (dstate 1), the way back dstate 3: two dstates of it left to explore."""
    return TopoMap(place_of={0: 0, 1: 1}, rotation={0: 0, 1: 0},
                   segments=(Segment(0, 1, 1, 1), Segment(1, 3, 0, 0)), paths=(),
                   stars={0: ("deadend", "midline"), 1: ("midline", "deadend", "midline", "midline")},
                   reverses={(0, 0): 1, (0, 1): 0, (1, 0): 2, (1, 2): 0, (1, 1): 3, (1, 3): 1})


def test_the_budget_is_three_travels_per_segment_and_unexplored_dstate_of_the_map() -> None:
    topo = _corridor_map()
    assert len(topo.undirected_segments()) == 1 and len(unexplored(topo)) == 2
    assert travel_budget(topo, 1000) == TRAVELS_PER_EDGE * 3
    assert travel_budget(topo, 4) == 4                       # the hard cap bounds it


def test_a_run_the_budget_ends_says_so_never_done() -> None:
    topo = _corridor_map()
    for reason in (budget_reason(9, topo, 1000), budget_reason(4, topo, 4)):
        assert reason.startswith("stopped after") and "travel budget" in reason
        assert not reason.startswith(STOP_DONE)
    assert "hard cap" in budget_reason(4, topo, 4) and "hard cap" not in budget_reason(9, topo, 1000)


def test_a_false_stop_excursion_is_no_part_of_the_travel_length() -> None:
    # 8 m along the corridor, a false stop: 1.5 m ahead and 1 m aside to its core and
    # back, then on to the place centre at 12 m.
    way = [P(float(x), 0.0) for x in range(9)]
    excursion = [P(9.0, 0.5), P(9.5, 1.0), P(9.0, 0.5), P(8.0, 0.0)]
    path = way + excursion + [P(float(x), 0.0) for x in range(9, 13)]
    detour = (len(way) - 1, len(way) + len(excursion) - 1)
    assert centre_to_centre(path, (12.0, 0.0)) > 14.5          # the old length counted it
    assert centre_to_centre(without_detours(path, 0, [detour]), (12.0, 0.0)) == pytest.approx(12.0)


@pytest.mark.slow
def test_a_dev_office_with_a_hall_keeps_one_trace() -> None:
    """random-office:5:3002 (development set): the travel into its hall had a
    false stop whose excursion made it 5 m longer than the way back, and A-length
    split the trace at visit 21; measured without the excursion, no split."""
    run = explore_world(load("random-office:5:3002"), seed=0, max_travels=22, count=False, out=None)
    assert run.cuts == []
