"""Extension P5, nearest matching of P3 (asp/position.lp, ``pos_nearest``): conformance.

The trace of ``asp/examples/around_block.lp`` with positions (as in
tests/test_position.py), and the loop-closing revisit (visit 4) misread as a
six-star: a door to the south-west and north-east (225 and 45 degrees, the
second read as a dead end) and its blocked west read as a corridor. No kind
of M1-M3 explains it (the fragment left out, a law differs across classes),
so only P3, the star read by heading, can put visit 4 at place 0; its scans
coincide with visit 0's (P4), so a new place there costs 4 at priority 4.

- ``pos_nearest=0`` (session 5's P3): every pair of dstates within A7's
  tolerance (30 + 10 * sqrt(4) = 50 degrees) is matched; 225 lies 45 degrees
  from both 270 and 180, 45 from both 0 and 90, so a dstate is matched twice,
  the realignment is impossible, and the loop never closes (visits 4 and 5
  unrecognised revisits).
- ``pos_nearest=1`` (P5): each dstate is matched only to its mutual nearest,
  so 270, 180, 90 and 0 match their twins and the door's two dstates none:
  the unique preferred map closes the loop with three items (the two
  unmatched dstates and the misread law), 3 < 4.

On the command line and on the library path (single-shot and online). With
``pos_nearest=0`` the rule is session 5's (tests/test_position.py keeps its
answers); with it on, test_position's cases, which match one to one, keep
their maps.
"""
from __future__ import annotations

import pytest
from test_position import (
    BLOCK,
    CASES,
    CORNERS,
    LOOP,
    OPEN,
    clingo_json,
    optimal,
    places,
    positions,
    with_visit_4,
)

from bridge.abduce import online
from bridge.abduce.abducer import solve
from bridge.abduce.online import abduce_online
from bridge.facts.schema import parse_text

DOORS = with_visit_4([(270, "deadend"), (225, "midline"), (180, "midline"), (90, "midline"),
                      (45, "deadend"), (0, "midline")], [(0, 3), (2, 5), (1, 4)], 5) \
    + positions(CORNERS) + "coincide(0,4).\n"
ON = {"misperception": 1, "position": 1, "pos_coincide": 1}
ITEMS = ["misperceived(4,misread(2))", "misperceived(4,realigned(1))", "misperceived(4,realigned(4))"]
KEPT_APART = ["misperceived(4,unrecognised)", "misperceived(5,unrecognised)"]
ARGS = ("-c", "misperception=1", "-c", "position=1", "-c", "pos_coincide=1", "--opt-mode=optN", "-n", "0")


def items(answer: list[str]) -> list[str]:
    return sorted(a for a in answer if a.startswith("misperceived("))


@pytest.mark.parametrize("nearest, expected, wrong", [(0, OPEN, KEPT_APART), (1, LOOP, ITEMS)])
def test_nearest_matching_bites_on_the_command_line(nearest: int, expected: dict, wrong: list) -> None:
    answers = optimal(clingo_json(DOORS, *ARGS, "-c", f"pos_nearest={nearest}"))
    assert len(answers) == 1
    assert places(answers[0]) == expected and items(answers[0]) == wrong


@pytest.mark.parametrize("nearest, expected, wrong", [(0, OPEN, KEPT_APART), (1, LOOP, ITEMS)])
def test_nearest_matching_bites_on_the_library_path(nearest: int, expected: dict, wrong: list) -> None:
    _same_map_single_shot_and_online(DOORS, {**ON, "pos_nearest": nearest}, expected, wrong)


def _same_map_single_shot_and_online(facts: str, consts: dict, expected: dict, wrong: list) -> None:
    """The library's single-shot map and the online one (on one Control, no
    trace split) put every visit at ``expected`` and judge ``wrong`` misread."""
    obs = parse_text(facts)
    result = solve(obs, consts=consts)
    assert result.map.place_of == expected and result.unique
    assert sorted(m.atom() for m in result.map.misperceived) == wrong
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None, consts=consts)
    assert run.result.map.place_of == expected and not run.cuts
    assert sorted(m.atom() for m in run.result.map.misperceived) == wrong


@pytest.mark.parametrize("name", sorted(CASES))
def test_one_to_one_cases_keep_their_maps(name: str) -> None:
    facts, item, _before, after = CASES[name]
    for nearest in (0, 1):
        result = solve(parse_text(facts), consts={"misperception": 1, "position": 1, "pos_nearest": nearest})
        assert result.map.place_of == after
        assert [m.atom() for m in result.map.misperceived] == ([item] if item else [])


# P6 (pos_pass_cost): the loop's revisit (visit 4, scans coinciding with
# visit 0's) misreads two laws within their class, and the visit after it
# (5, near corner 1) is read beyond recognition; visit 6 leaves 5 another
# way, so 5 is no phantom. At place 0, A2 sends the travel out of visit 4 to
# place 1, so that travel passed a place unseen (M7, 3): 2 + 3 = 5 against
# 4 for leaving the revisit unrecognised (P2 + P4). With a passed travel
# beside a confirmed revisit at cost 1: 2 + 1 = 3, and the loop closes.
_BLOCK_LINES = [ln.replace("dstate(4,0,deadend)", "dstate(4,0,none)").replace("dstate(4,1,deadend)", "dstate(4,1,none)")
                for ln in BLOCK.splitlines() if not ln.startswith(("dstate(5,", "reverse(5,", "heading(5,"))]
BESIDE = "\n".join(_BLOCK_LINES + [
    "dstate(5,0,midline). dstate(5,1,midline). dstate(5,2,midline). dstate(5,3,midline).",
    "reverse(5,0,2). reverse(5,2,0). reverse(5,1,3). reverse(5,3,1).",
    "heading(5,0,315). heading(5,1,225). heading(5,2,135). heading(5,3,45).",
    "travel(5,1,0). travel_length(5,1000).",
    "dstate(6,0,midline). dstate(6,1,midline). reverse(6,0,1). reverse(6,1,0). heading(6,0,225). heading(6,1,45).",
]) + "\n" + positions(CORNERS[:5] + [(2000, 300), (2700, 1000)]) + "coincide(0,4).\n"
APART = {v: v for v in range(7)}
JOINED = {**APART, 4: 0}
PASSED = ["misperceived(4,law(0))", "misperceived(4,law(1))", "misperceived(5,passed)"]


@pytest.mark.parametrize("cost, expected, wrong", [(3, APART, ["misperceived(4,unrecognised)"]),
                                                   (1, JOINED, PASSED)])
def test_passed_beside_a_revisit_bites_on_the_command_line(cost: int, expected: dict, wrong: list) -> None:
    answers = optimal(clingo_json(BESIDE, *ARGS, "-c", f"pos_pass_cost={cost}"))
    assert len(answers) == 1
    assert places(answers[0]) == expected and items(answers[0]) == wrong


@pytest.mark.parametrize("cost, expected, wrong", [(3, APART, ["misperceived(4,unrecognised)"]),
                                                   (1, JOINED, PASSED)])
def test_passed_beside_a_revisit_bites_on_the_library_path(cost: int, expected: dict, wrong: list) -> None:
    # Online the travel into 5 is closed when 5 arrives; the sweep after the
    # last visit opens it (test_the_sweep_opens_the_travel_out_of_a_revisit).
    _same_map_single_shot_and_online(BESIDE, {**ON, "pos_pass_cost": cost}, expected, wrong)


@pytest.mark.parametrize("sweep, joined", [(True, True), (False, False)])
def test_the_sweep_opens_the_travel_out_of_a_revisit(monkeypatch, sweep: bool, joined: bool) -> None:
    # Online, the travel into 5 (out of the revisit 4) is closed when 5
    # arrives, and 4 is judged unrecognised only at visit 6 (5 may be a
    # phantom while it is the latest visit), too late for open_for_revisit
    # asked about the latest two visits; the sweep after the last visit
    # opens it. Without the sweep the revisit stays unrecognised.
    monkeypatch.setattr(online, "SWEEP", sweep)
    obs = parse_text(BESIDE)
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None,
                        consts={**ON, "pos_pass_cost": 1})
    assert run.result.map.place_of == (JOINED if joined else APART)
