"""A travel that comes back to the place it left is no travel (issue 13, session 6)."""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from bridge.agents.explore import RETURNED_M, drive_dstate, explore_world
from bridge.agents.robot import ExploreError
from bridge.report.truth import partition_is_true, visit_true_places
from sim.worlds import load


class _Agent:
    """Departs to the arrival centres given, one per call."""

    def __init__(self, centres: list[tuple[float, float]]) -> None:
        self.centres = list(centres)
        self.calls = 0
        self.star = None

    def depart(self, star, dstate) -> tuple[float, float]:
        self.calls += 1
        self.star = SimpleNamespace(center=self.centres.pop(0))
        return 10.0 * self.calls, 0.0


HERE = SimpleNamespace(center=(0.0, 0.0))
EAST = SimpleNamespace(heading_rad=0.0)


def test_a_travel_to_another_place_is_driven_once() -> None:
    agent = _Agent([(12.0, 0.0)])
    assert drive_dstate(agent, HERE, EAST) == (10.0, 0.0) and agent.calls == 1


def test_a_travel_back_into_the_place_left_is_driven_again() -> None:
    agent = _Agent([(0.5 * RETURNED_M, 0.0), (12.0, 0.0)])
    assert drive_dstate(agent, HERE, EAST) == (20.0, 0.0) and agent.calls == 2


def test_coming_back_twice_stops_the_run_and_says_so() -> None:
    agent = _Agent([(0.3, 0.0), (0.2, 0.1)])
    with pytest.raises(ExploreError, match="came back to the place it left"):
        drive_dstate(agent, HERE, EAST)


@pytest.mark.slow
def test_the_development_world_whose_travel_came_back() -> None:
    """``random-office:5:6004`` (development set): a 0.8 m "travel" from a T
    back to itself made a false place and the run grew to 47 places for 24 by
    the 150-travel cap; driven again, the true map, unique (about 80 s)."""
    world = load("random-office:5:6004")
    run = explore_world(world, seed=0, max_travels=150, count=False, out=None)
    result = run.results[-1]
    assert result.unique and not run.cuts
    assert all(x.cm >= 100 * RETURNED_M for x in run.obs.lengths)
    assert partition_is_true(result.map, visit_true_places(world, [v.true_xy for v in run.visits]))
