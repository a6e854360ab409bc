"""Disambiguating travels in team runs (issue 13): when the team's preferred
map has nothing left to explore but is not unique, an idle robot drives a
travel that tells the equally preferred maps apart, as the one-robot explorer
does (``bridge.agents.disambiguate``); a team run that ends still ambiguous
says so, never "done"."""
from __future__ import annotations

import dataclasses

from bridge.abduce.topomap import Result, Segment
from bridge.agents.disambiguate import MAX_DISAMBIGUATING_TRAVELS, STOP_AMBIGUOUS, STOP_AMBIGUOUS_BUDGET
from bridge.agents.navigation import STOP_DONE, unexplored
from bridge.agents.team.loop import Team, done_reason
from sim.worlds import load


def _team_after_start_visits() -> tuple[Team, Result, float]:
    """A two-robot team on tmaze after both robots' start visits."""
    team = Team(load("tmaze"), 2, seed=0, start="dispersed", kidnap=None, cap=1000,
                appearance="off", out=None)
    result, now = None, 0.0
    while team.visits < 2:
        now, arrival = team.next_arrival()
        result = team.make_visit(arrival, now)
    assert result is not None and result.map is not None
    return team, result, now


def _ambiguous(result: Result) -> Result:
    """The same map beside one that also has a segment out of robot 0's
    place: leaving along that dstate tells the two maps apart (a fact only
    one of them predicts)."""
    a = result.map
    place = a.place_of[0]
    d = next(i for i, law in enumerate(a.stars[place]) if law != "none")
    b = dataclasses.replace(a, segments=(Segment(place, d, place, d),))
    return Result(map=a, unique=False, optimal=[a, b])


def test_an_idle_robot_drives_a_travel_that_tells_the_maps_apart() -> None:
    team, result, now = _team_after_start_visits()
    queued = len(team.queue)
    assert team.tell_apart(_ambiguous(result), now, max_travels=60)
    assert team.run.telling == 1
    assert len(team.queue) == queued + 1 and team.travels == 1
    mover = team.run.members[0]
    assert mover.busy and mover.claim is not None and mover.claim[0] == 0


def test_no_travel_when_the_map_is_unique_or_the_budgets_are_spent() -> None:
    team, result, now = _team_after_start_visits()
    unique = dataclasses.replace(result, unique=True, optimal=[result.map])
    assert not team.tell_apart(unique, now, max_travels=60)
    assert not team.tell_apart(_ambiguous(result), now, max_travels=0)
    team.run.telling = MAX_DISAMBIGUATING_TRAVELS
    assert not team.tell_apart(_ambiguous(result), now, max_travels=60)
    assert team.travels == 0


def test_a_team_run_left_ambiguous_never_says_done() -> None:
    _, result, _ = _team_after_start_visits()
    # The start map with a segment out of every unexplored dstate: nothing left.
    closed = dataclasses.replace(result.map, segments=tuple(Segment(p, d, p, d) for p, d in unexplored(result.map)))
    assert unexplored(result.map) and not unexplored(closed)
    done = Result(map=closed, unique=True, optimal=[closed])
    ambiguous = Result(map=closed, unique=False, optimal=[closed, closed])
    assert done_reason(done, verified=False, telling=0) == STOP_DONE
    assert done_reason(ambiguous, verified=False, telling=3) == STOP_AMBIGUOUS
    assert done_reason(ambiguous, verified=False, telling=MAX_DISAMBIGUATING_TRAVELS) == \
        STOP_AMBIGUOUS_BUDGET.format(n=MAX_DISAMBIGUATING_TRAVELS)
