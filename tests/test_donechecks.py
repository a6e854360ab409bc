"""Issue 13, session 13: the checks before done, one copy for every mode
(:mod:`bridge.agents.donechecks`). A team's robots each have an odometry
frame of their own, so the checks that compare odometry between visits
compare only visits of one trace; one robot compares all (as before)."""
from __future__ import annotations

import math
from types import SimpleNamespace

from bridge.abduce.topomap import Result
from bridge.agents import cycles, donechecks
from bridge.agents.navigation import STOP_DONE
from bridge.agents.revisit import STOP_MISSED_REVISIT
from bridge.agents.team.loop import done_reason
from bridge.facts.schema import Dstate, Observations, Travel
from tests.test_revisit import _corridor


def _star(degrees: list[float], laws: list[str]):
    """A star of dstates at these headings (clockwise order), these laws."""
    return SimpleNamespace(dstates=tuple(SimpleNamespace(heading_rad=math.radians(h), law=law)
                                         for h, law in zip(degrees, laws)))


END = _star([0, 180], ["midline", "deadend"])


def _visit(v: int, xy: tuple[float, float], star=END):
    return SimpleNamespace(visit=v, star=star, center=xy)


def _obs(travels: list[tuple[int, int]], visits: int) -> Observations:
    """Facts of ``visits`` two-dstate visits joined by ``travels`` (from, to)."""
    laws = ("midline", "deadend")
    return Observations(dstates=[Dstate(v, i, law) for v in range(visits) for i, law in enumerate(laws)],
                        travels=[Travel(u, 0, w, 0) for u, w in travels])


def test_a_revisit_is_looked_for_within_one_frame_only() -> None:
    visits = [_visit(0, (0.0, 0.0)), _visit(1, (0.5, 0.0))]        # one spot, one star, two places
    place_of = {0: 0, 1: 1}
    assert donechecks.missed(visits, place_of) == [(0, 1)]           # one robot: one frame
    assert donechecks.missed(visits, place_of, {0: 0, 1: 0}) == [(0, 1)]
    assert donechecks.missed(visits, place_of, {0: 0, 1: 1}) == []   # two robots' frames: no evidence


def test_a_team_map_that_keeps_one_robots_revisit_apart_is_not_done() -> None:
    topo = _corridor()
    result = Result(map=topo, unique=True, optimal=[topo])
    visits = [_visit(0, (0.0, 0.0)), _visit(1, (0.5, 0.0))]
    assert done_reason(result, False, 0) == STOP_DONE                # without the run's visits: no check
    one_trace = done_reason(result, False, 0, visits, _obs([(0, 1)], 2))
    assert one_trace.startswith(STOP_MISSED_REVISIT) and not one_trace.startswith(STOP_DONE)
    # the same odometry in two robots' unrelated frames says nothing: done
    assert done_reason(result, True, 0, visits, _obs([], 2)).startswith(STOP_DONE)


def _turned(xy: tuple[float, float], degrees: float) -> tuple[float, float]:
    c, s = math.cos(math.radians(degrees)), math.sin(math.radians(degrees))
    return c * xy[0] - s * xy[1], s * xy[0] + c * xy[1]


def test_a_cycle_is_measured_within_one_frame_only() -> None:
    # A true 10 m square of places 0-3. Robot A (visits 0-2, its own frame) drives
    # 0 -> 1 -> 2; robot B (visits 3-5, a frame turned 90 degrees) drives 2 -> 3 -> 0.
    square = [(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (0.0, 10.0)]
    centres = square[:3] + [_turned(xy, 90.0) for xy in (square[2], square[3], square[0])]
    visits = [_visit(v, xy) for v, xy in enumerate(centres)]
    place_of = {0: 0, 1: 1, 2: 2, 3: 2, 4: 3, 5: 0}
    travels = [(0, 1), (1, 2), (3, 4), (4, 5)]
    assert cycles.open_cycles(place_of, travels, donechecks.centres_of(visits))    # frames mixed: "open"
    frames = {0: 0, 1: 0, 2: 0, 3: 3, 4: 3, 5: 3}
    assert donechecks.open_short_cycles(place_of, travels, visits, frames) == []
    # within one frame a cycle that does not close is still found
    one = [_visit(v, xy) for v, xy in enumerate([(0.0, 0.0), (10.0, 0.0), (10.0, 10.0), (30.0, 10.0)])]
    ring = {0: 0, 1: 1, 2: 2, 3: 0}
    steps = [(0, 1), (1, 2), (2, 3)]
    found = donechecks.open_short_cycles(ring, steps, one)
    assert found and found == cycles.open_cycles(ring, steps, donechecks.centres_of(one))
    assert donechecks.open_short_cycles(ring, steps, one, {0: 0, 1: 0, 2: 0, 3: 0})


def test_checked_leaves_every_other_ending_alone() -> None:
    topo = _corridor()
    apart = [_visit(0, (0.0, 0.0)), _visit(1, (0.5, 0.0))]
    assert donechecks.checked("a travel came back, twice", topo, apart) == "a travel came back, twice"
    assert donechecks.checked(STOP_DONE, topo, apart).startswith(STOP_MISSED_REVISIT)
    assert donechecks.checked(STOP_DONE, topo, [_visit(0, (0.0, 0.0)), _visit(1, (9.0, 0.0))]) == STOP_DONE
