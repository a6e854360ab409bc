"""A finished map whose dead end saw open space is not called done (issue 13,
session 12: :mod:`bridge.agents.deadends`, ``CHECK_DEAD_ENDS``).

Develop ``wild-office:3:3002`` (robot seed 0): the junction of three 3-4 m
corridors (true place 4, four dstates) is read ``none leftwall``, a path ending
in the open, the map closes with 3 places for 8, unique, and before the check
the run said it was done. The junction's own scans saw open space 5 m and more
where no dstate leaves. A comfort-band world's dead ends see none.
"""
from __future__ import annotations

import pytest
from explore_cases import explore_scored

import sim.control as control
from bridge.agents import deadends, explore, seeing
from bridge.agents.navigation import STOP_DONE
from sim.worlds import load


def _run(name: str):
    return explore_scored(load(name))


@pytest.fixture(scope="module")
def wide_junction_run():
    # the run this file was written on: without the wild-office settings (on during session 15, off again;
    # with which this office's run ends otherwise, not said done)
    wide, laws = seeing.WIDE, control.WIDE_LAWS
    seeing.WIDE, control.WIDE_LAWS = frozenset(), False
    try:
        return _run("wild-office:3:3002")
    finally:
        seeing.WIDE, control.WIDE_LAWS = wide, laws


def test_the_wrong_map_of_a_wide_junction_read_as_a_dead_end_says_it_may_be_wrong(wide_junction_run) -> None:
    run, score = wide_junction_run
    assert not score["correct"] and run.results[-1].unique
    assert run.stopped.startswith(deadends.STOP_OPEN_DEAD_END)
    assert not run.stopped.startswith(STOP_DONE)
    # the visit named is a dead-end star (one outward dstate) that is no true dead end
    found = deadends.open_dead_ends(run.visits)
    assert found and all(len(run.visits[v].star.dstates) == 2 for v, _ in found)


def test_with_the_check_off_the_same_run_says_done(wide_junction_run, monkeypatch) -> None:
    run, _ = wide_junction_run
    result = run.results[-1]
    monkeypatch.setattr(deadends, "CHECK_DEAD_ENDS", False)
    assert explore.stop_reason(result, result.map, run.visits, run.obs) == STOP_DONE


def test_a_comfort_band_world_with_dead_ends_is_still_done() -> None:
    run, score = _run("tmaze")
    assert score["correct"]
    assert any(len(v.star.dstates) == 2 for v in run.visits)   # it has dead ends to check
    assert deadends.open_dead_ends(run.visits) == []
    assert run.stopped == STOP_DONE
