"""Kind M1o (asp/misperception.lp, switch ``mp_laws``): control laws misread
at the visits named ``mp_open`` only, the one-robot explorer's re-read before
a trace split (bridge/abduce/reread.py; issue 13).

Each case is one no map explains as read. On the command line (``python -m
clingo asp/ssh.lp FACTS.lp``) the kind bites only with ``-c mp_laws=1`` and
the misreading visit named ``mp_open``; on the library path the online
driver names the visits itself and splits only when one misread law does not
explain them (a kidnapped robot is still split off). With the switch off, or
on with no visit named, every answer is the SPEC's.
"""
from __future__ import annotations

import dataclasses
import io
import math
from types import SimpleNamespace

import pytest
from asp_cases import visit
from test_misperception import BRANCH, CASES, LPM_EXAMPLES, clingo_json, optimal_answers, places_in

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.online import OnlineRun, add_visit_online
from bridge.abduce.program import ASP_DIR
from bridge.abduce.topomap import Misperceived
from bridge.agents import cycles, rereadguard, wayin
from bridge.agents.explore import explore_world, stop_reason
from bridge.agents.navigation import STOP_DONE, no_departure_reason
from bridge.facts.schema import parse_file, parse_text
from bridge.report.mapjson import map_json
from bridge.report.outputs import write_outputs
from bridge.report.truth import truth_counts, truth_score, visit_true_places
from sim.worlds import load

BLOCK = (ASP_DIR / "examples" / "around_block.lp").read_text()
LAW = CASES["law"].facts   # visit 2 reads the dead end's way out `leftwall` (M1)

# Visit 2 reads both of the dead end's laws wrong (midline, deadend as
# leftwall, none; each within its class, M1): two misread laws are no
# misreading but another place, for the online driver.
TWICE = LAW.replace("dstate(2,0,leftwall). dstate(2,1,deadend).", "dstate(2,0,leftwall). dstate(2,1,none).")


def _items(answers: list[list[str]]) -> list[list[str]]:
    return [[a for a in answer if a.startswith("misperceived(")] for answer in answers]


def _optimal(facts: str, *args: str) -> list[list[str]]:
    return optimal_answers(clingo_json(facts, "--opt-mode=optN", "-n", "0", *args))


# ----------------------------------------------------------------- command line

@pytest.mark.parametrize("facts, opened, item, places", [
    (LAW, 2, "misperceived(2,law(0))", {0: 0, 1: 1, 2: 0, 3: 1}),
    (BRANCH, 3, "misperceived(3,branch(0))", {0: 0, 1: 1, 2: 0, 3: 1}),
])
def test_m1o_bites_on_the_command_line_at_the_named_visit_only(facts, opened, item, places) -> None:
    named = facts + f"mp_open({opened}).\n"
    assert clingo_json(facts, "-c", "mp_laws=1")["Models"]["Number"] == 0     # nothing named
    assert clingo_json(named)["Models"]["Number"] == 0                        # switch off
    assert clingo_json(facts + "mp_open(0).\n", "-c", "mp_laws=1")["Models"]["Number"] == 0
    on = _optimal(named, "-c", "mp_laws=1")
    assert _items(on) == [[item]]
    assert places_in(on[0]) == places


def test_m1o_counts_each_misread_law_and_stays_off_with_misperception_on() -> None:
    on = _optimal(TWICE + "mp_open(2).\n", "-c", "mp_laws=1")
    assert _items(on) == [["misperceived(2,law(0))", "misperceived(2,law(1))"]]
    # with misperception=1 the block is inert: M1o's items come from M1 itself
    full = _optimal(LAW + "mp_open(2).\n", "-c", "mp_laws=1", "-c", "misperception=1")
    assert _items(full) == [["misperceived(2,law(0))"]]


@pytest.mark.parametrize("example", LPM_EXAMPLES)
def test_switch_on_without_named_visits_keeps_every_answer(example: str) -> None:
    facts = (ASP_DIR / "examples" / f"{example}.lp").read_text()
    assert _optimal(facts, "-c", "mp_laws=1") == _optimal(facts)
    obs = parse_file(str(ASP_DIR / "examples" / f"{example}.lp"))
    off, on = solve(obs, count=True), solve(obs, count=True, consts={"mp_laws": 1})
    assert (on.map, on.optimal, on.candidates, on.cost) == (off.map, off.optimal, off.candidates, off.cost)


# ----------------------------------------------------------------- library path

def _online(facts: str, reread: bool) -> tuple[IncrementalAbducer, list[int], object, str]:
    obs = parse_text(facts)
    abducer, out, splits, result = IncrementalAbducer(), io.StringIO(), [], None
    for v in obs.visits():
        result, _, split = add_visit_online(abducer, obs.for_visit(v), count=True, cap=100,
                                            out=out, reread=reread)
        if split:
            splits.append(v)
    return abducer, splits, result, out.getvalue()


def test_online_reread_judges_the_law_instead_of_splitting() -> None:
    _, splits, off, _ = _online(LAW, reread=False)
    assert splits == [2] and off.map.num_places == 4
    abducer, splits, on, log = _online(LAW, reread=True)
    assert splits == [] and on.map.misperceived == (Misperceived(2, "law", 0),)
    assert on.map.place_of == CASES["law"].place_of and on.unique and on.candidates == 1
    assert abducer.laws_open == {2} and abducer.consts == {"mp_laws": 1}
    assert "re-read as misread control law(s): visit 2 law(0)" in log
    assert map_json(on, visits=4, travels=3)["misperceived"] == [{"visit": 2, "kind": "law", "dstate": 0}]


def test_online_reread_blames_the_misreading_visit_not_the_one_back() -> None:
    # Around the block (asp/examples/around_block.lp) with the second visit
    # of corner 0 (visit 4) reading a wall `none` (M1 within the terminal
    # class): as read it is a new place, and so is visit 5; the turn back
    # to it (visit 6, reading the wall right) leaves no map. Visit 6 alone
    # could be judged (at visit 4's false place: 6 places); opening the
    # latest visits at once judges visit 4 and closes the loop (4 places).
    facts = (BLOCK.replace("dstate(4,0,deadend).", "dstate(4,0,none).")
             + "travel(5,2,0). travel_length(5,2000).\n"
             + visit(6, ["deadend", "midline", "midline", "deadend"], [(0, 2), (1, 3)], [180, 90, 0, 270]))
    _, splits, _, _ = _online(facts, reread=False)
    assert splits == [6]
    abducer, splits, on, _ = _online(facts, reread=True)
    assert splits == [] and on.unique
    assert on.map.misperceived == (Misperceived(4, "law", 0),)
    assert on.map.place_of == {0: 0, 1: 1, 2: 2, 3: 3, 4: 0, 5: 1, 6: 0}
    assert abducer.laws_open == {4}


@pytest.mark.parametrize("facts", [(ASP_DIR / "examples" / "inconsistent.lp").read_text(), TWICE],
                         ids=["other-star-size", "two-laws"])
def test_a_kidnapped_robot_is_still_split_off(facts: str) -> None:
    # inconsistent.lp: the robot is moved to a crossing (4 dstates where the
    # dead end has 2); TWICE: a place that differs in two laws.
    abducer, splits, on, log = _online(facts, reread=True)
    assert splits == [2] and on.map is not None and on.map.misperceived == ()
    assert abducer.laws_open == set() and "splitting the trace" in log


# ----------------------------------------------------------------- explorer

@pytest.mark.slow
def test_develop_office_re_reads_the_misread_corridor_instead_of_splitting(monkeypatch) -> None:
    # Develop random-office:5:3003 with session 10's refuting on: at visit 39
    # no map explains the visits as read (visit 37 read its south corridor
    # `none`; session 10: a split there, 45 places for 22 at the travel cap).
    # Re-read, visit 37's law is judged misread and the run ends with the true
    # map (measured: 44 visits, 22 places, unique). About 1 min (7 at load 6).
    monkeypatch.setattr(cycles, "REFUTE_MERGES", True)
    monkeypatch.setattr(cycles, "REFUTE_MODE", "latest")     # session 10's refuting, as measured
    world = load("random-office:5:3003")
    run = explore_world(world, seed=0, max_travels=150, count=False, out=None, reread=True)
    topo = run.results[-1].map
    assert run.cuts == [] and topo.misperceived == (Misperceived(37, "branch", 1),)
    true_of = visit_true_places(world, [v.true_xy for v in run.visits])
    assert truth_score(topo, truth_counts(world), true_of)["correct"] is True


# ------------------------------------------- session 12: guards, facts.lp

# Around the block with visit 4 reading corner 0's wall `none` (as in
# test_online_reread_blames_the_misreading_visit_not_the_one_back): the
# re-read judges visit 4's law(0); visit 6 reads the wall as the place holds it.
BLAMED = (BLOCK.replace("dstate(4,0,deadend).", "dstate(4,0,none).")
          + "travel(5,2,0). travel_length(5,2000).\n"
          + visit(6, ["deadend", "midline", "midline", "deadend"], [(0, 2), (1, 3)], [180, 90, 0, 270]))


def _records(facts: str, laws: dict[tuple[int, int], str] | None = None) -> list[SimpleNamespace]:
    """Visit records with the stars the facts read (``laws``: (visit, dstate) read otherwise)."""
    obs, laws = parse_text(facts), laws or {}
    out = []
    for v in obs.visits():
        ds = sorted((d.index, laws.get((v, d.index), d.law)) for d in obs.dstates if d.visit == v)
        star = SimpleNamespace(dstates=[SimpleNamespace(law=law, heading_rad=0.0) for _, law in ds])
        out.append(SimpleNamespace(visit=v, star=star, center=(30.0 * v, 0.0)))   # apart: no revisit missed
    return out


def test_a_finished_map_rests_only_on_a_law_another_visit_re_observed() -> None:
    abducer, splits, on, _ = _online(BLAMED, reread=True)
    topo, visits = on.map, _records(BLAMED)
    assert splits == [] and on.unique and no_departure_reason(topo) == STOP_DONE
    # visit 6 read corner 0's wall `deadend`, as the place holds it: confirmed, done
    assert rereadguard.unconfirmed(topo, visits, abducer.laws_open) == []
    assert stop_reason(on, topo, visits, laws_open=abducer.laws_open) == STOP_DONE
    # without visit 6 it is one reading against another: may be wrong, not done
    alone = dataclasses.replace(topo, place_of={v: p for v, p in topo.place_of.items() if v != 6})
    assert [m for m, _, _ in rereadguard.unconfirmed(alone, visits, {4})] == [Misperceived(4, "law", 0)]
    reason = stop_reason(on, alone, visits, laws_open={4})
    assert reason.startswith("the preferred map may be wrong: 1 control law(s) judged misread (M1o)")
    assert "visit 4 law(0) read none, held deadend" in reason
    # a law judged misread by full misperception (no visit named mp_open) is not M1o's
    assert stop_reason(on, alone, visits, laws_open=()) == STOP_DONE


def test_a_way_on_judged_absent_is_never_finished(monkeypatch: pytest.MonkeyPatch) -> None:
    # The same map, had visit 4 read the wall as a corridor (M1b, `midline`
    # judged `deadend`): re-observed by visit 6 or not, a corridor the robot
    # saw is one the map never lets it drive.
    abducer, _, on, _ = _online(BLAMED, reread=True)
    topo = dataclasses.replace(on.map, misperceived=(Misperceived(4, "branch", 0),))
    visits = _records(BLAMED, {(4, 0): "midline"})
    assert [(m.visit, read, held) for m, read, held in rereadguard.unconfirmed(topo, visits, {4})] \
        == [(4, "midline", "deadend")]
    assert stop_reason(on, topo, visits, laws_open={4}).startswith("the preferred map may be wrong")
    monkeypatch.setattr(rereadguard, "REREAD_GUARD", False)
    assert stop_reason(on, topo, visits, laws_open={4}) == STOP_DONE


def _star(*dstates: tuple[float, str]) -> SimpleNamespace:
    return SimpleNamespace(dstates=[SimpleNamespace(heading_rad=math.radians(h), law=law) for h, law in dstates])


def test_a_star_without_the_way_in_is_found() -> None:
    north = math.radians(90)
    # develop wild-office:3:13001:3's visit 10: arrived going north at a
    # four-way place, read only its east dead end and west corridor
    across = _star((351, "deadend"), (171, "midline"))
    assert round(wayin.way_in_gap(across, north)) == 99
    # a corner turning east, and a T: the corridor it came by is in the star
    assert wayin.way_in_gap(_star((270, "midline"), (0, "midline")), north) == pytest.approx(0, abs=1e-6)
    assert round(wayin.way_in_gap(_star((0, "midline"), (265, "midline"), (180, "deadend")), north)) == 5
    assert wayin.way_in_gap(across, None) is None                      # the start
    visits = [SimpleNamespace(visit=0, star=across, arrival_heading=None),
              SimpleNamespace(visit=1, star=across, arrival_heading=north),
              SimpleNamespace(visit=2, star=across, arrival_heading=0.0)]   # came west along it
    assert [v for v, _ in wayin.missing_ways_in(visits)] == [1]


def test_a_done_map_with_a_star_that_lost_the_way_in_is_not_done(monkeypatch: pytest.MonkeyPatch) -> None:
    _, _, result, _ = _online(BLOCK, reread=False)
    topo = result.map
    assert no_departure_reason(topo) == STOP_DONE and result.unique
    lost = [SimpleNamespace(visit=0, star=_star((0, "midline")), arrival_heading=None, center=(0.0, 0.0)),
            SimpleNamespace(visit=1, star=_star((351, "deadend"), (171, "midline")),
                            arrival_heading=math.radians(90), center=(30.0, 0.0))]
    reason = stop_reason(result, topo, lost)
    assert reason.startswith("the preferred map may be unfinished") and "visit 1 (99 deg off)" in reason
    monkeypatch.setattr(wayin, "WAY_IN_CHECK", False)
    assert stop_reason(result, topo, lost) == STOP_DONE


def test_facts_lp_of_a_run_that_re_read_names_the_open_visits(tmp_path) -> None:
    # The library path's map, and the command line's on the facts.lp the run wrote.
    abducer, _, on, _ = _online(BLAMED, reread=True)
    run = OnlineRun(obs=parse_text(BLAMED), result=on, counts=[1], capped=[False],
                    laws_open=sorted(abducer.laws_open))
    write_outputs(run, str(tmp_path), constants=abducer.consts)
    facts = (tmp_path / "facts.lp").read_text()
    assert "#const mp_laws=1." in facts and "mp_open(4).\n" in facts
    answers = optimal_answers(clingo_json(facts, "--opt-mode=optN", "-n", "0"))
    assert _items(answers) == [["misperceived(4,law(0))"]]
    assert places_in(answers[0]) == on.map.place_of
    # without the mp_open facts (before session 12) the command line found no map
    bare = facts.replace("mp_open(4).\n", "")
    assert clingo_json(bare)["Models"]["Number"] == 0
