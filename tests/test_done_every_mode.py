"""A wrong map is not called done in any mode (issue 13, session 13): the
team's and the views mode's endings ask the checks before done the
one-robot explorer asks (:mod:`bridge.agents.donechecks`).

Develop ``wild-office:3:3002`` (robot seed 0): the one-robot explorer's map
is wrong (3 places for 8: a wide junction read as a dead end), unique and
finished; session 12's dead-end check keeps it from "done". Before this
session a team (``bridge.agents.team.loop.done_reason``) or the views mode
(its steering map) finishing with that map said done: they asked none of the
checks. Here the same finished map, with the same visits and facts, is put
to the team's and the views mode's endings.
"""
from __future__ import annotations

import pytest

import sim.control as control
from bridge.agents import deadends, seeing
from bridge.agents.explore import explore_world
from bridge.agents.navigation import STOP_DONE
from bridge.agents.team.loop import done_reason
from bridge.agents.views import STOP_VIEWS_DONE, _ClassicExplorer
from bridge.report.truth import truth_counts, truth_score, visit_true_places
from sim.worlds import load


@pytest.fixture(autouse=True)
def narrow(monkeypatch):
    """Every check here without the wild-office settings, as the run below."""
    monkeypatch.setattr(seeing, "WIDE", frozenset())
    monkeypatch.setattr(control, "WIDE_LAWS", False)


@pytest.fixture(scope="module")
def wrong_finished():
    # the run this file was written on: without the wild-office settings (on during session 15, off again;
    # with which this office's run does not finish)
    world = load("wild-office:3:3002")
    wide, laws = seeing.WIDE, control.WIDE_LAWS
    seeing.WIDE, control.WIDE_LAWS = frozenset(), False
    try:
        run = explore_world(world, seed=0, max_travels=150, count=False, cap=1000, out=None)
    finally:
        seeing.WIDE, control.WIDE_LAWS = wide, laws
    score = truth_score(run.results[-1].map, truth_counts(world),
                        visit_true_places(world, [v.true_xy for v in run.visits]))
    assert not score["correct"] and run.results[-1].unique
    return world, run


def test_a_team_finishing_with_the_wrong_map_does_not_say_done(wrong_finished, monkeypatch) -> None:
    _, run = wrong_finished
    result = run.results[-1]
    assert done_reason(result, False, 0) == STOP_DONE          # as the team said before: no visits, no check
    reason = done_reason(result, True, 0, run.visits, run.obs)
    assert reason.startswith(deadends.STOP_OPEN_DEAD_END) and not reason.startswith(STOP_DONE)
    monkeypatch.setattr(deadends, "CHECK_DEAD_ENDS", False)
    assert done_reason(result, False, 0, run.visits, run.obs) == STOP_DONE


def _views_ending(world, run) -> str:
    """The views mode's ending when its steering map is ``run``'s at its last visit."""
    explorer = _ClassicExplorer(world, 0, cap=1000, count_lpm=False, views="laser", noise=None)
    explorer.steer = run
    v = run.visits[-1].visit
    assert explorer.departure(v, run.results[-1], max_travels=150) is None
    return explorer.run.stopped


def test_the_views_mode_finishing_with_the_wrong_steering_map_does_not_say_done(wrong_finished,
                                                                                 monkeypatch) -> None:
    world, run = wrong_finished
    ending = _views_ending(world, run)
    assert ending.startswith("the steering map: " + deadends.STOP_OPEN_DEAD_END)
    assert not ending.startswith(STOP_VIEWS_DONE)
    monkeypatch.setattr(deadends, "CHECK_DEAD_ENDS", False)
    assert _views_ending(world, run) == STOP_VIEWS_DONE
