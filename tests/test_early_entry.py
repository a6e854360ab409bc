"""Issue 13, session 13: a junction entered before a restarted travel could
stop there is stopped at once the travel is armed
(``bridge.agents.earlyentry``). Develop ``random-office:6:7005`` and
``random-office:5:11002`` passed a 4-way junction so (a false stop at a dead
end core 3 m off the axis, the junction entered 0.7 m after the restart,
before ``sim.control.travel`` arms its stop test at 1.0 + 0.5 m) and then
doubled their maps."""
from __future__ import annotations

import pytest

from bridge.agents import earlyentry
from bridge.agents.earlyentry import EarlyEntry
from bridge.agents.explore import explore_world
from bridge.report.truth import visit_true_places
from sim.control import CLEAR_RUN, LEAVE_DISTANCE
from sim.worlds import load

STEP = 0.05    # metres per step along x


def _drive(leg: EarlyEntry, entry_at: float, core=(5.0, 0.0), until: float = 4.0) -> list[float]:
    """Where along x the stop test says yes on a straight leg whose detector
    enters a place (at ``core``) at ``entry_at`` m and stays in it."""
    said, x = [], 0.0
    while x <= until:
        entered = abs(x - entry_at) < STEP / 2
        if leg.says_stop((x, 0.0), entered, x >= entry_at, core if x >= entry_at else None):
            said.append(round(x, 2))
        x += STEP
    return said


def test_a_restarted_legs_early_entry_stops_once_armed() -> None:
    said = _drive(EarlyEntry(True, rejected=[(0.0, 3.0)]), entry_at=0.3)
    assert said[0] == 0.3                       # the entry itself (the travel is not armed: no stop)
    armed_at = said[1]
    # said again only once the travel's own arming has passed: 1 m gone and
    # 0.5 m clear after the entry (with the margin), not at every step
    assert armed_at >= LEAVE_DISTANCE and armed_at - 0.3 >= CLEAR_RUN
    assert armed_at <= LEAVE_DISTANCE + CLEAR_RUN + 3 * earlyentry.ARM_MARGIN_M
    assert all(b - a > CLEAR_RUN for a, b in zip(said[1:], said[2:]))


def test_the_first_leg_and_an_entry_after_arming_are_as_before() -> None:
    assert _drive(EarlyEntry(False), entry_at=0.3) == [0.3]      # the place the travel leaves
    assert _drive(EarlyEntry(True), entry_at=2.0) == [2.0]       # an armed entry: the usual stop


def test_a_rejected_core_and_the_switch_off_keep_no_entry(monkeypatch) -> None:
    assert _drive(EarlyEntry(True, rejected=[(5.5, 0.5)]), entry_at=0.3) == [0.3]
    monkeypatch.setattr(earlyentry, "STOP_EARLY_ENTRY", False)
    assert _drive(EarlyEntry(True), entry_at=0.3) == [0.3]


def _fifth_visit(monkeypatch, on: bool) -> int | None:
    monkeypatch.setattr(earlyentry, "STOP_EARLY_ENTRY", on)
    world = load("random-office:6:7005")
    run = explore_world(world, seed=0, max_travels=5, count=False, out=None)
    return visit_true_places(world, [v.true_xy for v in run.visits])[5]


@pytest.mark.slow
def test_the_junction_north_of_place_2_is_visited(monkeypatch) -> None:
    # true place 2 (30.7, 0) -> north: place 8 (30.7, 10.4), a 4-way junction,
    # then place 13 (30.7, 20.9); the old stop test passed 8 unseen
    assert _fifth_visit(monkeypatch, True) == 8
    assert _fifth_visit(monkeypatch, False) == 13
