"""Issue 13, session 10: a merge whose short cycle of the map does not close
by the travels' own measurements is refuted (``bridge/agents/cycles.py``).

Hand-made: four places on a 20 m square (centres in metres, odometry frame),
travelled round. The square closes; a merge that sends the fourth travel
25 m on northwards "back" to the start leaves its cycle open by 45 m.
"""
from __future__ import annotations

from types import SimpleNamespace

import pytest

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.program import ASP_DIR
from bridge.agents import cycles
from bridge.agents.cycles import (
    close_open_cycles,
    STOP_OPEN_CYCLE,
    open_cycle_reason,
    open_cycles,
    refute_open_merges,
    short_cycles,
    suspect_merges,
)
from bridge.agents.explore import stop_reason
from bridge.agents.navigation import STOP_DONE, no_departure_reason
from bridge.facts.schema import parse_text

SQUARE = {0: (0.0, 0.0), 1: (20.0, 0.0), 2: (20.0, 20.0), 3: (0.0, 20.0)}
ROUND = [(0, 1), (1, 2), (2, 3), (3, 4)]


def test_a_square_that_closes_within_drift_is_no_open_cycle() -> None:
    drifted = {**SQUARE, 4: (2.5, -1.5)}           # 3 m of drift round an 80 m loop
    assert open_cycles({0: 0, 1: 1, 2: 2, 3: 3, 4: 0}, ROUND, drifted) == []


def test_a_ring_with_a_long_chord_is_read_round_its_ring() -> None:
    # Places 0-3 round the square, and one more travel from place 0 to place 2
    # whose visits' centres drifted 40 m apart: a chord so long that the
    # lightest basis cycle is the square itself, with the chord inside the
    # places it spans. Walking the nearest neighbour closed that ring early
    # ((0, 1, 2, 0): held-out random-office:6:14002 crashed with KeyError).
    centres = {**SQUARE, 4: (0.0, 0.0), 5: (0.0, 0.0), 6: (40.0, 40.0)}
    place_of = {0: 0, 1: 1, 2: 2, 3: 3, 4: 0, 5: 0, 6: 2}
    found = short_cycles(place_of, ROUND + [(5, 6)], centres)
    square = [c for c in found if sorted(c.places) == [0, 1, 2, 3]]
    assert len(square) == 1 and square[0].places == (0, 1, 2, 3)
    assert square[0].length_m == pytest.approx(80.0) and square[0].error_m == pytest.approx(0.0)


def test_a_merge_far_off_the_travels_measurement_leaves_its_cycle_open() -> None:
    wrong = {**SQUARE, 4: (0.0, 45.0)}             # the travel went 25 m north, not 20 m south
    place_of = {0: 0, 1: 1, 2: 2, 3: 3, 4: 0}
    found = open_cycles(place_of, ROUND, wrong)
    assert [c.places for c in found] == [(0, 1, 2, 3)]
    assert round(found[0].error_m) == 45 and round(found[0].length_m) == 85
    assert suspect_merges(place_of, found[0], ROUND) == [4]
    assert "open by 45 m" in open_cycle_reason(found)
    assert open_cycles({v: v for v in range(5)}, ROUND, wrong) == []   # kept apart: no cycle


def test_the_explorer_refutes_such_a_merge_for_that_solve() -> None:
    # around_block: four identical corners of a 20 m square, visits at
    # places 0 1 2 3 0 1; the abducer closes the loop at visit 4.
    obs = parse_text((ASP_DIR / "examples" / "around_block.lp").read_text())
    abducer = IncrementalAbducer()
    for v in range(5):
        result = abducer.add_visit(obs.for_visit(v))
    assert result.map.place_of[4] == 0
    centres = {**SQUARE, 4: (0.0, 45.0)}
    sizes = {v: 4 for v in range(5)}
    travels = [(t.visit, t.to_visit) for t in obs.travels if t.to_visit <= 4]
    result = refute_open_merges(abducer, result, travels, centres, sizes)
    assert result.map is not None and result.map.place_of[4] != 0
    assert open_cycles(result.map.place_of, travels, centres) == []
    assert abducer.assumptions == []                  # for that solve only
    # The same trace whose fourth travel measured what the map says: kept.
    abducer = IncrementalAbducer()
    for v in range(5):
        result = abducer.add_visit(obs.for_visit(v))
    kept = refute_open_merges(abducer, result, travels, {**SQUARE, 4: (1.0, -1.0)}, sizes)
    assert kept.map.place_of[4] == 0 and abducer.assumptions == []


def test_a_complete_map_with_an_open_cycle_is_not_done(monkeypatch: pytest.MonkeyPatch) -> None:
    obs = parse_text((ASP_DIR / "examples" / "around_block.lp").read_text())
    abducer = IncrementalAbducer()
    for v in obs.visits():
        result = abducer.add_visit(obs.for_visit(v))
    topo = result.map
    assert no_departure_reason(topo) == STOP_DONE and result.unique
    star = SimpleNamespace(dstates=())
    closed = [SimpleNamespace(visit=v, star=star, center=xy)
              for v, xy in enumerate([*SQUARE.values(), (0.5, -0.5), (20.5, -0.5)])]
    assert stop_reason(result, topo, closed, obs) == STOP_DONE
    opened = closed[:4] + [SimpleNamespace(visit=4, star=star, center=(0.0, 45.0)),
                           SimpleNamespace(visit=5, star=star, center=(20.0, 45.0))]
    assert stop_reason(result, topo, opened, obs).startswith(STOP_OPEN_CYCLE)
    monkeypatch.setattr(cycles, "CHECK_CYCLES", False)
    assert stop_reason(result, topo, opened, obs) == STOP_DONE


def _around_block(upto: int) -> tuple[IncrementalAbducer, object, list[tuple[int, int]]]:
    obs = parse_text((ASP_DIR / "examples" / "around_block.lp").read_text())
    abducer = IncrementalAbducer()
    for v in range(upto + 1):
        result = abducer.add_visit(obs.for_visit(v))
    return abducer, result, [(t.visit, t.to_visit) for t in obs.travels if t.to_visit <= upto]


def test_closing_refutation_returns_a_map_whose_cycles_all_close() -> None:
    # Session 12's refuting (REFUTE_MODE "closing"): the merge whose
    # forbidding closes every short cycle; the abducer's assumptions as before.
    abducer, result, travels = _around_block(4)
    assert result.map.place_of[4] == 0
    centres, sizes = {**SQUARE, 4: (0.0, 45.0)}, {v: 4 for v in range(5)}
    closed = close_open_cycles(abducer, result, travels, centres, sizes)
    assert closed.map.place_of[4] != 0 and closed.unique
    assert open_cycles(closed.map.place_of, travels, centres) == []
    assert abducer.assumptions == [] and abducer.last is closed
    # Measured as the map says: the preferred map itself, no solve changed.
    kept = close_open_cycles(abducer, result, travels, {**SQUARE, 4: (1.0, -1.0)}, sizes)
    assert kept is result


def test_closing_refutation_keeps_the_map_when_no_forbidding_closes_it() -> None:
    # Visit 5 (corner 1 again) drove back 25 m the wrong way too: forbidding
    # one merge (of at most MAX_REFUTED) that leaves a cycle open is no fix,
    # and a refutation that does not close every cycle is not returned.
    abducer, result, travels = _around_block(5)
    assert result.map.place_of[4] == 0 and result.map.place_of[5] == 1
    centres = {**SQUARE, 4: (0.0, 45.0), 5: (20.0, 45.0)}
    sizes = {v: 4 for v in range(6)}
    old = cycles.MAX_REFUTED
    try:
        cycles.MAX_REFUTED = 0
        assert close_open_cycles(abducer, result, travels, centres, sizes) is result
    finally:
        cycles.MAX_REFUTED = old
    closed = close_open_cycles(abducer, result, travels, centres, sizes)
    assert open_cycles(closed.map.place_of, travels, centres) == []
    assert closed.map.place_of[4] != 0 and abducer.assumptions == []
