"""Misperception kind M1g, a bent star (asp/misperception.lp, ``-c mp_bend=D``): conformance.

The trace: a dead end in the west, east to a crossing, on east to a dead end,
back west to the crossing and on to the west dead end. On the way back the
crossing's north arm is read pointing at 130 degrees instead of 90 (a branch
seen through another door of a wide junction): two of its radial angles are
40 degrees off the place's, more than A1's head_tol (30). A2 and A3 send the
way back from the east dead end to the crossing, so no map explains the trace
as read. With misperception on and M1g off the best explanation is a travel
that passed a place unseen (M7, cost 3) and two more places; with
``mp_bend=60`` the unique preferred map is the true one, naming exactly
``misperceived(3,bent)``. With the arm read at 170 degrees (80 off, beyond
mp_bend) M1g does not apply. Each on the command line and on the library path
(single-shot and online on one Control). With ``mp_bend`` at or below
head_tol, every answer of ``asp/examples`` is the one without it.
"""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from asp_cases import CONSISTENT_LPM_EXAMPLES, assert_switch_changes_no_answer, visit

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.program import ASP_DIR
from bridge.abduce.topomap import Misperceived
from bridge.facts.schema import parse_file, parse_text


def dead_end(v: int, facing: int) -> str:
    """A dead end reached facing ``facing``: dstate 0 into the wall, 1 back out."""
    return visit(v, ["deadend", "midline"], [(0, 1)], [facing, (facing + 180) % 360])


def crossing(v: int, headings: list[int]) -> str:
    """A crossing of four corridors, headings clockwise from the one faced."""
    return visit(v, ["midline"] * 4, [(0, 2), (1, 3)], headings)


def trace(north_back: int) -> str:
    """The trace, the crossing's north arm read at ``north_back`` degrees on the way back."""
    return (dead_end(0, 180) + "travel(0,1,0).\n" + crossing(1, [0, 270, 180, 90]) + "travel(1,0,0).\n"
            + dead_end(2, 0) + "travel(2,1,0).\n" + crossing(3, [180, north_back, 0, 270])
            + "travel(3,0,0).\n" + dead_end(4, 180))


BENT = trace(130)
TRUE_PLACES = {0: 0, 1: 1, 2: 2, 3: 1, 4: 0}


def clingo_optimal(facts: str, *args: str) -> list[list[str]]:
    """The optimal answers of ``python -m clingo asp/ssh.lp FACTS.lp ARGS`` (all of them)."""
    with tempfile.NamedTemporaryFile("w", suffix=".lp", delete=False) as handle:
        handle.write(facts)
    proc = subprocess.run([sys.executable, "-m", "clingo", str(ASP_DIR / "ssh.lp"), handle.name, "--outf=2",
                           "--opt-mode=optN", "-n", "0", *args], check=False, capture_output=True, text=True,
                          timeout=120)
    Path(handle.name).unlink()
    data = json.loads(proc.stdout)
    witnesses = data["Call"][0].get("Witnesses", [])
    if not witnesses:
        return []
    best = witnesses[-1].get("Costs")
    return [sorted(w["Value"]) for w in witnesses[-data["Models"].get("Optimal", 1):] if w.get("Costs") == best]


def places_in(answer: list[str]) -> dict[int, int]:
    return {int(a[6:-1].split(",")[0]): int(a[6:-1].split(",")[1]) for a in answer if a.startswith("place(")}


def test_bent_star_bites_on_the_command_line() -> None:
    assert clingo_optimal(BENT) == [], "the trace must be one no map explains as read"
    off = clingo_optimal(BENT, "-c", "misperception=1")
    assert off and all("misperceived(3,bent)" not in a for a in off)
    assert all(places_in(a) != TRUE_PLACES for a in off)
    on = clingo_optimal(BENT, "-c", "misperception=1", "-c", "mp_bend=60")
    assert len(on) == 1, f"the preferred map must be unique, got {len(on)}"
    assert [a for a in on[0] if a.startswith("misperceived(")] == ["misperceived(3,bent)"]
    assert places_in(on[0]) == TRUE_PLACES


def test_a_bend_beyond_mp_bend_is_no_bent_star() -> None:
    on = clingo_optimal(trace(170), "-c", "misperception=1", "-c", "mp_bend=60")
    assert on and all("misperceived(3,bent)" not in a for a in on)
    assert all(places_in(a) != TRUE_PLACES for a in on)


def test_bent_star_bites_on_the_library_path() -> None:
    obs = parse_text(BENT)
    assert solve(obs).map is None
    off = solve(obs, consts={"misperception": 1})
    assert off.map.place_of != TRUE_PLACES
    result = solve(obs, consts={"misperception": 1, "mp_bend": 60})
    assert result.unique
    assert result.map.misperceived == (Misperceived(3, "bent", None),)
    assert result.map.place_of == TRUE_PLACES


def test_online_abducer_reads_a_bent_star_on_one_control() -> None:
    obs = parse_text(BENT)
    abducer = IncrementalAbducer({"misperception": 1, "mp_bend": 60})
    for v in obs.visits():
        result = abducer.add_visit(obs.for_visit(v))
        assert result.map is not None, f"no map after visit {v}"
    assert result.unique and result.map.misperceived == (Misperceived(3, "bent", None),)
    assert result.map.place_of == TRUE_PLACES
    assert all(len(parts) == 2 for parts in abducer.ground_log[1:])   # no rebuild


@pytest.mark.parametrize("example", CONSISTENT_LPM_EXAMPLES)
def test_switch_at_head_tol_or_below_changes_no_answer(example: str) -> None:
    obs = parse_file(ASP_DIR / "examples" / f"{example}.lp")
    assert_switch_changes_no_answer(obs, {"mp_bend": 30})


@pytest.mark.parametrize("example", CONSISTENT_LPM_EXAMPLES)
def test_switch_on_keeps_the_preferred_maps_of_consistent_examples(example: str) -> None:
    obs = parse_file(ASP_DIR / "examples" / f"{example}.lp")
    base = solve(obs, consts={"misperception": 1})
    bent = solve(obs, consts={"misperception": 1, "mp_bend": 60})
    assert (bent.map, bent.cost, bent.unique) == (base.map, base.cost, base.unique)
    assert bent.map.misperceived == ()
