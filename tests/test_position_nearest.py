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

from bridge.abduce.abducer import solve
from bridge.abduce.online import abduce_online
from bridge.facts.schema import parse_text
from test_position import CASES, CORNERS, LOOP, OPEN, clingo_json, optimal, places, positions, with_visit_4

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
    obs = parse_text(DOORS)
    consts = {**ON, "pos_nearest": nearest}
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
