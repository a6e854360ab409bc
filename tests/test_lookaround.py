"""The second look around a hall (issue 13, session 6): where, and only where."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from bridge.agents.explore import explore_world
from bridge.agents.lookaround import LOOK_CLEARANCE_M, LOOK_SHARE, look_points, needs_look
from bridge.report.truth import partition_is_true, visit_true_places
from sim.worlds import load


def _star(clearance: float) -> SimpleNamespace:
    """A place at (10, 0) with gateways east (14, 0) and north (10, 3), listed north first."""
    north = SimpleNamespace(point=(10.0, 3.0), outward_rad=1.5708)
    east = SimpleNamespace(point=(14.0, 0.0), outward_rad=0.0)
    return SimpleNamespace(center=(10.0, 0.0), gateways=(north, east), core_clearance_m=clearance)


def test_only_a_core_far_from_every_wall_is_looked_around() -> None:
    assert needs_look(_star(LOOK_CLEARANCE_M + 1.0))
    assert not needs_look(_star(1.2))              # a corridor junction: walls near
    assert not needs_look(None)


def test_the_look_points_lie_part_way_to_each_gateway_in_heading_order() -> None:
    points = look_points(_star(3.0))
    assert points == [(10.0 + LOOK_SHARE * 4.0, 0.0), (10.0, LOOK_SHARE * 3.0)]


@pytest.mark.slow
def test_the_hall_of_a_development_world_is_read_alike_on_every_visit() -> None:
    """``random-office:5:6001`` (development set): without the second look,
    one visit of its 7 m hall read a fragment at a corner gap, the trace was
    split and the run ended at the travel cap with 51 places for 23; with
    it, no split and the true map, unique (about 90 s)."""
    world = load("random-office:5:6001")
    run = explore_world(world, seed=0, max_travels=150, count=False, out=None)
    result = run.results[-1]
    assert not run.cuts and result.unique
    assert partition_is_true(result.map, visit_true_places(world, [v.true_xy for v in run.visits]))
