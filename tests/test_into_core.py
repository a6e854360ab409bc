"""Issue 13, session 8: a robot stopped further than INTO_CORE_M from the
centre of the star it read drives into the place and reads the star again
there before the visit is recorded (``bridge.agents.lookaround.into_core``).

The two in-sample sweep runs it was built on (``tmaze``, session 6-7's
development robot seeds): each ended with a wrong map, unique, said done,
and each gives the true map with it; with the rule switched off
(INTO_CORE_M infinite: the old behaviour) each is wrong again."""
from __future__ import annotations

import math

import pytest

from bridge.agents import robot
from bridge.agents.explore import explore_world
from bridge.agents.navigation import STOP_DONE
from bridge.report.truth import partition_is_true, visit_true_places
from sim.noise import SimNoise
from sim.worlds import load

#: (robot seed, noise): at drift 0.03 a dead end's star was read 2.2 m short of
#: its centre (that visit at no true place); at range noise 0.05 the T was read
#: 1.5 m short with its east arm as ``none`` (3 places for 4).
CASES = [(3, {"odometry_drift": 0.03}), (4, {"range_noise": 0.05})]


def _explore(seed: int, knob: dict):
    world = load("tmaze")
    run = explore_world(world, seed=seed, max_travels=40, count=False, out=None, noise=SimNoise(**knob))
    return run, visit_true_places(world, [v.true_xy for v in run.visits])


@pytest.mark.parametrize("seed, knob", CASES)
def test_the_visit_is_recorded_at_the_place(seed: int, knob: dict) -> None:
    run, truth = _explore(seed, knob)
    topo = run.results[-1].map
    assert None not in truth
    assert partition_is_true(topo, truth) and topo.num_places == 4
    assert run.stopped == STOP_DONE


@pytest.mark.parametrize("seed, knob", CASES)
def test_without_it_the_map_is_wrong(seed: int, knob: dict, monkeypatch) -> None:
    monkeypatch.setattr(robot, "INTO_CORE_M", math.inf)
    run, truth = _explore(seed, knob)
    topo = run.results[-1].map
    assert not (None not in truth and partition_is_true(topo, truth) and topo.num_places == 4)
