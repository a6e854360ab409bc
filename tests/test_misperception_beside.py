"""Misperception kind M11, a travel passed beside a revisit its star recognises
(asp/misperception.lp, ``-c mp_beside=C``), and the end sweep over pairs whose
stars agree as read (bridge.abduce.agreeing): conformance.

The trace of ``asp/examples/around_block.lp`` with positions (as in
tests/test_position.py): the loop's revisit (visit 4) reads corner 0's star
exactly, and stood where visit 0 did (P2: a new place there costs 2 at
priority 4), but the visit after it (5, near corner 1) is read beyond
recognition (a crossing of four corridors, 3 m from corner 1: no P2 there)
and visit 6 leaves 5 another way, so 5 is no phantom. At place 0, A2 sends
the travel out of visit 4 to place 1, whose star is not 5's: the merge needs
that travel to have passed a place unseen (M7, 3), against 2 for leaving the
revisit unrecognised. With M11 at 1 the travel beside the revisit (whose
star agrees as read) costs 1 < 2, and the loop closes with exactly
``misperceived(5,passed)``. With positions off, or M11 off (3, the default),
every answer is as before (M7's).

Online, the travel into 5 is closed to M7 when 5 arrives and visit 4 is
judged unrecognised only at visit 6 (5 may be a phantom while it is the
latest visit): the end sweep opens it, either P2's (sweep_revisits) or the
sweep over pairs whose stars agree as read (sweep_agreeing), which needs no
P2 item.
"""
from __future__ import annotations

import pytest
from asp_cases import CONSISTENT_LPM_EXAMPLES, assert_switch_changes_no_answer
from test_position import BLOCK, CASES, CORNERS, clingo_json, optimal, places, positions

from bridge.abduce import online
from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.agreeing import agreeing_pairs, star_rotations, sweep_agreeing
from bridge.abduce.online import abduce_online, add_visit_online
from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import parse_file, parse_text

_LINES = [ln for ln in BLOCK.splitlines() if not ln.startswith(("dstate(5,", "reverse(5,", "heading(5,"))]
BESIDE = "\n".join(_LINES + [
    "dstate(5,0,midline). dstate(5,1,midline). dstate(5,2,midline). dstate(5,3,midline).",
    "reverse(5,0,2). reverse(5,2,0). reverse(5,1,3). reverse(5,3,1).",
    "heading(5,0,315). heading(5,1,225). heading(5,2,135). heading(5,3,45).",
    "travel(5,1,0). travel_length(5,1000).",
    "dstate(6,0,midline). dstate(6,1,midline). reverse(6,0,1). reverse(6,1,0). heading(6,0,225). heading(6,1,45).",
]) + "\n" + positions(CORNERS[:5] + [(2000, 300), (2700, 1000)])
ON = {"misperception": 1, "position": 1}
APART = {v: v for v in range(7)}
JOINED = {**APART, 4: 0}
ARGS = ("-c", "misperception=1", "-c", "position=1", "--opt-mode=optN", "-n", "0")
CASES_M11 = [(3, APART, ["misperceived(4,unrecognised)"]), (1, JOINED, ["misperceived(5,passed)"])]


def items(answer: list[str]) -> list[str]:
    return sorted(a for a in answer if a.startswith("misperceived("))


@pytest.mark.parametrize("cost, expected, wrong", CASES_M11)
def test_passed_beside_a_star_revisit_bites_on_the_command_line(cost: int, expected: dict, wrong: list) -> None:
    answers = optimal(clingo_json(BESIDE, *ARGS, "-c", f"mp_beside={cost}"))
    assert len(answers) == 1
    assert places(answers[0]) == expected and items(answers[0]) == wrong


def test_without_positions_m11_is_inert_on_the_command_line() -> None:
    args = ("-c", "misperception=1", "--opt-mode=optN", "-n", "0")
    assert optimal(clingo_json(BESIDE, *args, "-c", "mp_beside=1")) == optimal(clingo_json(BESIDE, *args))


@pytest.mark.parametrize("cost, expected, wrong", CASES_M11)
def test_passed_beside_a_star_revisit_bites_on_the_library_path(cost: int, expected: dict, wrong: list) -> None:
    obs = parse_text(BESIDE)
    result = solve(obs, consts={**ON, "mp_beside": cost})
    assert result.unique and result.map.place_of == expected
    assert sorted(m.atom() for m in result.map.misperceived) == wrong
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None,
                        consts={**ON, "mp_beside": cost})
    assert run.result.map.place_of == expected and not run.cuts
    assert sorted(m.atom() for m in run.result.map.misperceived) == wrong


def test_the_star_sweep_opens_the_travel_out_of_the_revisit() -> None:
    # Online without any end sweep the revisit stays apart; sweep_agreeing,
    # given the pair (0, 4) by agreeing_pairs, opens the travels into and out
    # of both and keeps the cheaper map with 4 at place 0.
    obs = parse_text(BESIDE)
    consts = {**ON, "mp_beside": 1}
    abducer = IncrementalAbducer(consts)
    for v in obs.visits():
        result, _, _ = add_visit_online(abducer, obs.for_visit(v), count=False, cap=10, out=None)
    assert result.map.place_of == APART
    assert agreeing_pairs(obs, consts) == [(0, 4)]
    swept = sweep_agreeing(abducer, result, obs)
    assert swept.map.place_of == JOINED
    assert sorted(m.atom() for m in swept.map.misperceived) == ["misperceived(5,passed)"]


@pytest.mark.parametrize("flag, expected", [(False, APART), (True, JOINED)])
def test_abduce_online_ends_with_the_star_sweep_when_switched_on(monkeypatch, flag: bool, expected: dict) -> None:
    # P2's sweep (sweep_revisits) left out, so that only the star sweep can join the pair.
    monkeypatch.setattr(online, "sweep_revisits", lambda abducer, result, *args: result)
    monkeypatch.setattr(online, "SWEEP_AGREEING", flag)
    obs = parse_text(BESIDE)
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None,
                        consts={**ON, "mp_beside": 1})
    assert run.result.map.place_of == expected


def test_star_rotations_read_a1_and_a7() -> None:
    corner = [("deadend", 2, 0), ("deadend", 3, 270), ("midline", 0, 180), ("midline", 1, 90)]
    turned = [(law, r, (h + 90) % 360) for law, r, h in corner]
    assert star_rotations(corner, corner, 4, 30, 10) == [0]
    assert star_rotations(turned, corner, 1, 30, 10) == []           # 90 degrees off, A7 allows 40
    assert star_rotations(turned, corner, 100, 30, 10) == [0]        # 100 travels apart: 130 allowed
    misread = [("none", 2, 0)] + corner[1:]
    assert star_rotations(misread, corner, 4, 30, 10) == []          # a law misread: not as read


@pytest.mark.parametrize("example", CONSISTENT_LPM_EXAMPLES)
def test_switch_changes_no_answer_without_positions(example: str) -> None:
    obs = parse_file(ASP_DIR / "examples" / f"{example}.lp")
    assert_switch_changes_no_answer(obs, {"mp_beside": 1})


@pytest.mark.parametrize("name", sorted(CASES))
def test_position_cases_keep_their_maps(name: str) -> None:
    facts, item, _before, after = CASES[name]
    result = solve(parse_text(facts), consts={**ON, "mp_beside": 1})
    assert result.map.place_of == after
    assert [m.atom() for m in result.map.misperceived] == ([item] if item else [])
