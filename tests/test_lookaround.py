"""The second look around a hall (issue 13, session 6): where, and only where."""
from __future__ import annotations

from types import SimpleNamespace

from bridge.agents.lookaround import LOOK_CLEARANCE_M, LOOK_SHARE, look_points, needs_look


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
