"""A finished map whose opening read as a door may be a corridor 1.1-1.2 m
wide is not called done (:mod:`bridge.agents.narrowopenings`,
``CHECK_NARROW_OPENINGS``; session 14).

The world is drawn by hand: a 2 m corridor 10 m long, then a second leg 8 m
long, 1.15 m wide, turning 70 degrees left (a corner place and two dead ends:
3 places). The corner's gateway into the narrow leg measures 0.50 m
half-width, under the 0.55 m minimum, so the corner reads as a dead end and
the map closes with 2 places, unique.
"""
from __future__ import annotations

import math

import pytest
from explore_cases import explore_scored

from bridge.agents import explore, narrowopenings
from bridge.agents.navigation import STOP_DONE
from sim.corridors import network_world
from sim.geometry import Pose
from sim.worlds import load


def narrow_leg_world(leg_width_m: float):
    """The L of the module text with its second leg ``leg_width_m`` wide."""
    turn = math.radians(20.0)            # the leg runs 20 degrees above west: a 70-degree turn
    nodes = [(0.0, 0.0), (0.0, 10.0), (-8.0 * math.cos(turn), 10.0 + 8.0 * math.sin(turn))]
    return network_world("narrow-leg", nodes, [(0, 1), (1, 2)], [2.0, leg_width_m], (),
                         Pose(0.0, 0.0, math.pi / 2))


def _run(world):
    return explore_scored(world, max_travels=20)


@pytest.fixture(scope="module")
def narrow_run():
    return _run(narrow_leg_world(1.15))


def test_a_corridor_read_as_a_door_makes_a_wrong_map_that_says_it_may_be_wrong(narrow_run) -> None:
    run, score = narrow_run
    assert not score["correct"] and run.results[-1].unique
    assert run.results[-1].map.num_places == 2 and score["num_places"] == 3
    assert run.stopped.startswith(narrowopenings.STOP_NARROW_OPENING)
    found = narrowopenings.narrow_openings(run.visits)
    # the corner (visit 1) is named, and the fragment it would gain leaves west-north-west, into the leg
    assert [v for v, _ in found] == [1]
    assert abs(math.remainder(math.radians(found[0][1]) - math.radians(160.0), 2 * math.pi)) < math.radians(30)


def test_with_the_check_off_the_same_run_says_done(narrow_run, monkeypatch) -> None:
    run, _ = narrow_run
    result = run.results[-1]
    monkeypatch.setattr(narrowopenings, "CHECK_NARROW_OPENINGS", False)
    assert explore.stop_reason(result, result.map, run.visits, run.obs) == STOP_DONE


def test_a_comfort_band_world_with_dead_ends_is_still_done() -> None:
    run, score = _run(load("tmaze"))
    assert score["correct"] and run.stopped == STOP_DONE
    assert narrowopenings.narrow_openings(run.visits) == []
