"""Extension M, misperception (SPEC section 7, asp/misperception.lp): conformance.

Each kind gets the smallest trace that shows it bites: a fact file no map
explains as read (with ``-c misperception=0``, the default, clingo finds no
model), whose preferred map with ``-c misperception=1`` names exactly the
expected ``misperceived(...)`` item and puts the visits where the truth
does. Each case is run on the command line (``python -m clingo asp/ssh.lp
FACTS.lp``) and on the library path (single-shot and online, on one
clingo.Control). Then: with the switch off every answer
of ``asp/examples`` is the one of the encoding without misperception.lp,
and with it on every example that has a map keeps its preferred maps.

Stars are written clockwise (headings decrease), numbered from the dstate
the robot faces on arrival; headings are true world headings (no drift).
"""
from __future__ import annotations

import dataclasses
import io
import json
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import NamedTuple

import pytest
from asp_cases import entry_without, visit

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.online import abduce_online, add_visit_online, earliest_failure
from bridge.abduce.program import ASP_DIR
from bridge.abduce.topomap import Misperceived
from bridge.facts.schema import parse_file, parse_text
from bridge.report.mapjson import map_json

EXAMPLES = sorted(p.stem for p in (ASP_DIR / "examples").glob("*.lp"))
LPM_EXAMPLES = [e for e in EXAMPLES if not e.startswith("views")]


def dead_end(v: int, facing: int) -> str:
    """A dead end reached facing ``facing`` degrees: dstate 0 points on into
    the wall (deadend), dstate 1 leads back out (midline)."""
    return visit(v, ["deadend", "midline"], [(0, 1)], [facing, (facing + 180) % 360])


def tee(v: int) -> str:
    """The T junction of these cases, reached facing north from its stem:
    north (none beyond: deadend), east, south (the stem), west."""
    return visit(v, ["deadend", "midline", "midline", "midline"], [(0, 2), (1, 3)],
                 [90, 0, 270, 180])


def plus(v: int) -> str:
    """The crossing of these cases, reached facing west: west, north, east,
    south, all corridors."""
    return visit(v, ["midline"] * 4, [(0, 2), (1, 3)], [180, 90, 0, 270])


# The Y junction: a through corridor north-south and a branch to the
# north-east at 40 degrees (its inward dstate, south-west at 220, deadend).
def wye(v: int, first: int) -> str:
    """The Y junction numbered from the dstate at heading ``first``."""
    ring = [(90, "midline"), (40, "midline"), (270, "midline"), (220, "deadend")]
    start = [h for h, _ in ring].index(first)
    order = ring[start:] + ring[:start]
    index = {h: i for i, (h, _) in enumerate(order)}
    pairs = [(index[90], index[270]), (index[40], index[220])]
    return visit(v, [law for _, law in order], [tuple(sorted(p)) for p in pairs],
                 [h for h, _ in order])


class Case(NamedTuple):
    """A trace no map explains as read, the one item the preferred map must
    name, and the place of every visit in that map."""

    facts: str
    misperceived: tuple[int, str]     # (visit, item) as in misperceived(V, ITEM)
    place_of: dict[int, int | None]   # None: the visit is no place (phantom)


CASES: dict[str, Case] = {
    # M1: out of a dead end north to a T, back to the dead end, which now
    # reads its way out as a left-wall corridor (a corridor of borderline
    # width). A3 sends the way back to the dead end; its law differs.
    "law": Case(
        visit(0, ["midline", "deadend"], [(0, 1)], [90, 270]) + "travel(0,0,0).\n" + tee(1) + "travel(1,2,1).\n"
        + visit(2, ["leftwall", "deadend"], [(0, 1)], [90, 270]) + "travel(2,0,0).\n" + tee(3),
        (2, "law(0)"), {0: 0, 1: 1, 2: 0, 3: 1}),
    # M2: west dead end, east to a T (stem south), on east to a dead end,
    # back west: the T is seen as a plain corridor (its stem unseen), then
    # on to the west dead end.
    "unseen": Case(
        dead_end(0, 180)
        + "travel(0,1,0).\n"
        + visit(1, ["midline", "midline", "midline", "deadend"], [(0, 2), (1, 3)], [0, 270, 180, 90])
        + "travel(1,0,0).\n" + dead_end(2, 0) + "travel(2,1,0).\n"
        + visit(3, ["midline", "midline"], [(0, 1)], [180, 0]) + "travel(3,0,0).\n"
        + dead_end(4, 180),
        (3, "unseen(1)"), {0: 0, 1: 1, 2: 2, 3: 1, 4: 0}),
    # M3: the same corridor with a plain corridor place in the middle; on
    # the way back a door to the south is read as a branch.
    "spurious": Case(
        dead_end(0, 180)
        + "travel(0,1,0).\n" + visit(1, ["midline", "midline"], [(0, 1)], [0, 180])
        + "travel(1,0,0).\n" + dead_end(2, 0) + "travel(2,1,0).\n"
        + visit(3, ["midline", "deadend", "midline", "midline"], [(0, 2), (1, 3)], [180, 90, 0, 270])
        + "travel(3,0,0).\n" + dead_end(4, 180),
        (3, "spurious(1)"), {0: 0, 1: 1, 2: 2, 3: 1, 4: 0}),
    # M4: clutter in the corridor makes a place on the way east (visit 1),
    # not on the way back: the dead end reached going west is the start,
    # and the lengths add up (5 m + 5 m out, 10 m back).
    "phantom": Case(
        dead_end(0, 180) + "travel(0,1,0). travel_length(0,500).\n"
        + visit(1, ["midline", "midline"], [(0, 1)], [0, 180]) + "travel(1,0,0). travel_length(1,500).\n"
        + dead_end(2, 0) + "travel(2,1,0). travel_length(2,1000).\n" + dead_end(3, 180),
        (1, "phantom"), {0: 0, 1: None, 2: 2, 3: 0}),
    # M5: from the Y north to a dead end and back; then the robot takes the
    # north-east branch, but the departure is read as north (50 degrees
    # away): north already led to a dead end 10 m off at heading 90, this
    # one is 4 m off at heading 40.
    "departure": Case(
        wye(0, 90) + "travel(0,0,0). travel_length(0,1000).\n"
        + dead_end(1, 90) + "travel(1,1,0). travel_length(1,1000).\n"
        + wye(2, 270) + "travel(2,2,0). travel_length(2,400).\n"
        + dead_end(3, 40) + "travel(3,1,0). travel_length(3,400).\n" + wye(4, 220),
        (2, "departure(3)"), {0: 0, 1: 1, 2: 0, 3: 3, 4: 0}),
    # M6: back from the north dead end to the Y, the arrival is read on the
    # south-west dstate (50 degrees from south), which no one can arrive on
    # from the north; then out along the north-east branch.
    "arrival": Case(
        wye(0, 90) + "travel(0,0,0).\n" + dead_end(1, 90) + "travel(1,1,1).\n"
        + wye(2, 270) + "travel(2,3,0).\n" + dead_end(3, 40),
        (2, "arrival(0)"), {0: 0, 1: 1, 2: 0, 3: 3}),
    # M7: from a crossing west to a dead end; back east, the robot passes
    # the crossing without a visit and stops at a dead end beyond it, then
    # comes back west to the crossing. A2 and A3 send the way back from the
    # west dead end to the crossing, which is no dead end (and a phantom
    # cannot turn back): only the travel 1 -> 2 passing a place explains it.
    "passed": Case(
        plus(0) + "travel(0,0,0).\n" + dead_end(1, 180) + "travel(1,1,0).\n"
        + dead_end(2, 0) + "travel(2,1,0).\n" + plus(3),
        (2, "passed"), {0: 0, 1: 1, 2: 2, 3: 0}),
}


# ----------------------------------------------------------------- command line

def clingo_json(facts: str, *args: str) -> dict:
    """``python -m clingo asp/ssh.lp FACTS.lp ARGS --outf=2`` as a user runs it."""
    with tempfile.NamedTemporaryFile("w", suffix=".lp", delete=False) as handle:
        handle.write(facts)
    proc = subprocess.run([sys.executable, "-m", "clingo", str(ASP_DIR / "ssh.lp"), handle.name,
                           "--outf=2", *args], capture_output=True, text=True, timeout=120)
    Path(handle.name).unlink()
    return json.loads(proc.stdout)


def optimal_answers(data: dict) -> list[list[str]]:
    """The optimal answer sets of an ``--opt-mode=optN -n 0`` run."""
    witnesses = data["Call"][0].get("Witnesses", [])
    if not witnesses:
        return []
    best = witnesses[-1].get("Costs")
    return [sorted(w["Value"]) for w in witnesses[-data["Models"].get("Optimal", 1):]
            if w.get("Costs") == best]


def places_in(answer: list[str]) -> dict[int, int]:
    return {int(a[6:-1].split(",")[0]): int(a[6:-1].split(",")[1])
            for a in answer if a.startswith("place(")}


@pytest.mark.parametrize("kind", sorted(CASES))
def test_kind_bites_on_the_command_line(kind: str) -> None:
    case = CASES[kind]
    off = clingo_json(case.facts)
    assert off["Models"]["Number"] == 0, "the trace must be one no map explains as read"
    on = optimal_answers(clingo_json(case.facts, "-c", "misperception=1",
                                     "--opt-mode=optN", "-n", "0"))
    assert len(on) == 1, f"the preferred map must be unique, got {len(on)}"
    items = [a for a in on[0] if a.startswith("misperceived(")]
    visit_, item = case.misperceived
    assert items == [f"misperceived({visit_},{item})"]
    assert places_in(on[0]) == {v: p for v, p in case.place_of.items() if p is not None}


# M1b (misperception=2 only): back at the T from the dead end, its blocked
# north (deadend) is read as a corridor (midline): a law across the classes.
BRANCH = (visit(0, ["midline", "deadend"], [(0, 1)], [90, 270]) + "travel(0,0,0).\n" + tee(1)
          + "travel(1,2,1).\n" + visit(2, ["midline", "deadend"], [(0, 1)], [90, 270])
          + "travel(2,0,0).\n" + tee(3).replace("dstate(3,0,deadend)", "dstate(3,0,midline)"))


def test_branch_misread_bites_only_with_misperception_2() -> None:
    assert clingo_json(BRANCH)["Models"]["Number"] == 0
    def items(answers: list[list[str]]) -> list[list[str]]:
        return [[a for a in answer if a.startswith("misperceived(")] for answer in answers]
    level2 = optimal_answers(clingo_json(BRANCH, "-c", "misperception=2", "--opt-mode=optN", "-n", "0"))
    assert items(level2) == [["misperceived(3,branch(0))"]]
    assert places_in(level2[0]) == {0: 0, 1: 1, 2: 0, 3: 1}
    # misperception=1 has no such kind: the cheapest is visit 3 as a pending phantom (2)
    level1 = optimal_answers(clingo_json(BRANCH, "-c", "misperception=1", "--opt-mode=optN", "-n", "0"))
    assert items(level1) == [["misperceived(3,phantom)"]]
    library = solve(parse_text(BRANCH), consts={"misperception": 2})
    assert library.unique and library.map.misperceived == (Misperceived(3, "branch", 0),)


def test_phantom_needs_the_joined_length_to_fit() -> None:
    # A6 judges the joined travel by the sum of its two lengths: back in
    # 5 m instead of 10 m, the phantom explanation no longer fits.
    facts = CASES["phantom"].facts.replace("travel_length(2,1000)", "travel_length(2,500)")
    on = optimal_answers(clingo_json(facts, "-c", "misperception=1", "--opt-mode=optN", "-n", "0"))
    assert all("misperceived(1,phantom)" not in answer for answer in on)


def test_misread_dstates_are_only_near_ones() -> None:
    # mp_turn bounds M5: with 45 degrees the north-east branch (50 away)
    # is no longer a possible misreading of north.
    on = optimal_answers(clingo_json(CASES["departure"].facts, "-c", "misperception=1",
                                     "-c", "mp_turn=45", "--opt-mode=optN", "-n", "0"))
    assert all("misperceived(2,departure(3))" not in answer for answer in on)


# ------------------------------------------------------- switch off / on, examples

def _entry_without_misperception() -> str:
    """An entry file like ssh.lp without misperception.lp (the SPEC's encoding)."""
    return entry_without("misperception.lp")


def _facts_file(example: str) -> Path:
    """An example of asp/examples, or a fixture of tests/data/asp (real-log facts)."""
    fixture = Path(__file__).resolve().parent / "data" / "asp" / f"{example}.lp"
    return fixture if fixture.exists() else ASP_DIR / "examples" / f"{example}.lp"


#: Real-log facts no map explains as read (the M7 hooks must add nothing when off).
REAL_FIXTURES = ["freiburg_head"]


def _answers(entry: str, example: str, *args: str) -> list[tuple[str, ...]]:
    proc = subprocess.run([sys.executable, "-m", "clingo", entry, str(_facts_file(example)),
                           "--outf=2", *args], capture_output=True, text=True, timeout=300)
    data = json.loads(proc.stdout)
    return sorted(tuple(sorted(w["Value"])) + tuple(f"cost={w.get('Costs')}" for _ in [0])
                  for w in data["Call"][0].get("Witnesses", []))


@pytest.mark.parametrize("example", LPM_EXAMPLES + REAL_FIXTURES)
@pytest.mark.parametrize("a7", ["1", "0"])
def test_switch_off_leaves_every_candidate_map_unchanged(example: str, a7: str) -> None:
    bare = _entry_without_misperception()
    args = ("-n", "0", "--opt-mode=ignore", "-c", f"a7={a7}")
    assert _answers(str(ASP_DIR / "ssh.lp"), example, *args) == _answers(bare, example, *args)


@pytest.mark.parametrize("example", EXAMPLES + REAL_FIXTURES)
def test_switch_off_leaves_every_preferred_map_unchanged(example: str) -> None:
    # The view examples have a great many optimal maps: compare the first
    # optimum found and its cost there (the same program gives the same run).
    bare = _entry_without_misperception()
    args = (("-n", "0", "--opt-mode=optN", "--quiet=1") if not example.startswith("views")
            else ("--opt-mode=opt", "--quiet=1", "-c", "v_display=0"))
    assert _answers(str(ASP_DIR / "ssh.lp"), example, *args) == _answers(bare, example, *args)


@pytest.mark.parametrize("example", [e for e in LPM_EXAMPLES if e != "inconsistent"])
def test_switch_on_keeps_the_preferred_maps_of_consistent_examples(example: str) -> None:
    off = optimal_answers(clingo_json((ASP_DIR / "examples" / f"{example}.lp").read_text(),
                                      "--opt-mode=optN", "-n", "0"))
    on_data = clingo_json((ASP_DIR / "examples" / f"{example}.lp").read_text(),
                          "-c", "misperception=1", "--opt-mode=optN", "-n", "0")
    on = optimal_answers(on_data)
    assert off and on == off       # same maps, and no misperceived/2 atom in them
    assert on_data["Models"]["Costs"][0] == 0


def test_switch_on_explains_the_inconsistent_example() -> None:
    # The crossing reported back at the dead end (asp/examples/inconsistent.lp):
    # as read no map exists; with misperception the trace has a map, and the
    # one visit judged wrong is visit 2.
    on = optimal_answers(clingo_json((ASP_DIR / "examples" / "inconsistent.lp").read_text(),
                                     "-c", "misperception=1", "--opt-mode=optN", "-n", "0"))
    assert on
    for answer in on:
        items = [a for a in answer if a.startswith("misperceived(")]
        assert items and all(a.startswith("misperceived(2,") for a in items)


# ----------------------------------------------------------------- library path

def _expected(case: Case) -> tuple[Misperceived, ...]:
    visit_, item = case.misperceived
    name, _, rest = item.partition("(")
    return (Misperceived(visit_, name, int(rest.rstrip(")")) if rest else None),)


@pytest.mark.parametrize("kind", sorted(CASES))
def test_kind_bites_on_the_library_path(kind: str) -> None:
    case = CASES[kind]
    obs = parse_text(case.facts)
    assert solve(obs).map is None
    result = solve(obs, consts={"misperception": 1}, count=True)
    assert result.unique
    assert result.map.misperceived == _expected(case)
    assert result.map.place_of == {v: p for v, p in case.place_of.items() if p is not None}
    assert result.candidates >= 1


@pytest.mark.parametrize("kind", sorted(CASES))
def test_online_abducer_explains_each_kind_on_one_control(kind: str) -> None:
    # Visit by visit on one clingo.Control: no map as read after some
    # visit; with misperception on, never a visit without a map (so the
    # online driver never splits), and at the end the single-shot answer.
    case = CASES[kind]
    obs = parse_text(case.facts)
    assert earliest_failure(obs) is not None
    abducer = IncrementalAbducer({"misperception": 1})
    for v in obs.visits():
        result = abducer.add_visit(obs.for_visit(v))
        assert result.map is not None, f"no map after visit {v}"
    assert result.unique and result.map.misperceived == _expected(case)
    assert all(len(parts) == 2 for parts in abducer.ground_log[1:])   # no rebuild
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], consts={"misperception": 1},
                        out=None)
    assert run.cuts == [] and run.result.map.misperceived == _expected(case)


def test_aligned_visits_map_their_dstates_through_the_fragment() -> None:
    # M2: visit 3 saw the T as a corridor; its dstates are the place's
    # west (2) and east (0), and the stem (1, 3) has no dstate of visit 3.
    topo = solve(parse_text(CASES["unseen"].facts), consts={"misperception": 1}).map
    assert [topo.place_dstate(3, i) for i in (0, 1)] == [2, 0]
    assert topo.visit_dstate(3, 0) == 1
    with pytest.raises(ValueError):
        topo.visit_dstate(3, 1)


# ----------------------------------------------------------------- outputs

def test_map_json_lists_what_the_map_judged_wrong() -> None:
    result = solve(parse_text(CASES["unseen"].facts), consts={"misperception": 1})
    data = map_json(result, visits=5, travels=4)
    assert data["misperceived"] == [{"visit": 3, "kind": "unseen", "place_dstate": 1}]
    assert map_json(solve(parse_text(CASES["unseen"].facts.split("travel(2,1,0).")[0])),
                    visits=3, travels=2)["misperceived"] == []
    phantom = solve(parse_text(CASES["phantom"].facts), consts={"misperception": 1})
    assert map_json(phantom, visits=4, travels=3)["misperceived"] == [{"visit": 1, "kind": "phantom"}]
    assert all(1 not in place["visits"] for place in map_json(phantom, visits=4, travels=3)["places"])
    passed = solve(parse_text(CASES["passed"].facts), consts={"misperception": 1})
    assert map_json(passed, visits=4, travels=3)["misperceived"] == [{"visit": 2, "kind": "passed"}]
    assert passed.map.misperceived[0].describe().startswith("visit 2 was reached by a travel that passed")


def test_solve_prints_one_line_per_misperceived_item(tmp_path: Path) -> None:
    facts = tmp_path / "departure.lp"
    facts.write_text(CASES["departure"].facts)
    run = [sys.executable, "-m", "bridge", "solve", str(facts)]
    off = subprocess.run(run, capture_output=True, text=True, timeout=120)
    assert off.returncode == 1 and "none exists after visit 3" in off.stdout
    on = subprocess.run(run + ["-c", "misperception=1"], capture_output=True, text=True, timeout=120)
    assert on.returncode == 0
    lines = [x for x in on.stdout.splitlines() if "misperceived" in x]
    assert lines == ["  misperceived: visit 2 was left along its dstate 3, not the one read  "
                     "[misperceived(2,departure(3))]"]


def test_explore_refuses_misperception_where_it_is_not_wired(tmp_path: Path) -> None:
    proc = subprocess.run([sys.executable, "-m", "bridge", "explore", "--world", "aces", "--out",
                           str(tmp_path), "--robots", "2", "--misperception", "on"],
                          capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2 and "one robot in lpm mode only" in proc.stderr


# ------------------------------------------------------- M7 online, a real log

def test_online_driver_opens_m7_only_where_nothing_else_explains() -> None:
    # The driver closes each new travel to M7; at visit 3 no map explains
    # the visits, so it opens the latest travels (3, then 2 and 3) and keeps
    # open only the one the preferred map passes.
    case = CASES["passed"]
    obs = parse_text(case.facts)
    abducer = IncrementalAbducer({"misperception": 1})
    out = io.StringIO()
    for v in obs.visits():
        result, _, split = add_visit_online(abducer, obs.for_visit(v), count=True, cap=10, out=out)
        assert not split and result.map is not None
    assert result.map.misperceived == _expected(case) and result.unique
    closed = {a.arguments[0].number: on for a, on in abducer.externals.items()}
    assert closed == {1: True, 2: False, 3: True}
    assert "visit 3: no map explains it by misread places; the travel into visit(s) [2] passed" in out.getvalue()


def test_m7_is_not_used_online_when_another_kind_explains() -> None:
    # Every other kind's case: the online driver never opens a travel.
    for kind in sorted(set(CASES) - {"passed"}):
        obs = parse_text(CASES[kind].facts)
        abducer = IncrementalAbducer({"misperception": 1})
        for v in obs.visits():
            add_visit_online(abducer, obs.for_visit(v), count=False, cap=1, out=None)
        assert all(abducer.externals.values()), kind


FREIBURG_HEAD = Path(__file__).resolve().parent / "data" / "asp" / "freiburg_head.lp"


def test_a_real_log_head_is_replayed_without_a_split() -> None:
    # Freiburg 079, first 12 visits: split at visits 3, 7 and 11 by M1-M6
    # alone. With M7 no split, and the online driver (M7 only where nothing
    # else explains, the latest travels first) reaches the single-shot
    # optimum's cost (M7 free everywhere), with some travel passed.
    obs = parse_file(str(FREIBURG_HEAD))
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], consts={"misperception": 1},
                        out=None, count=False)
    assert run.cuts == []
    assert any(m.kind == "passed" for m in run.result.map.misperceived)
    single = solve(obs, consts={"misperception": 1})
    assert solve(obs).map is None and run.result.cost == single.cost
    off = abduce_online([obs.for_visit(v) for v in obs.visits()], out=None, count=False)
    assert off.cuts                     # with the switch off the trace is still split


def test_a_passed_travel_keeps_the_trace_where_a_split_would_fold() -> None:
    # M7 drops the travel's segment but keeps the trace: A7 still compares
    # the east dead end (visit 2) with the west one (visit 1), whose headings
    # are opposite, so they are two places. Split at visit 2 instead (a
    # kidnap: no A7 across), the two dead ends and both crossings fold into
    # two places.
    obs = parse_text(CASES["passed"].facts)
    passed = solve(obs, consts={"misperception": 1}).map
    assert passed.num_places == 3
    split = dataclasses.replace(obs, travels=[t for t in obs.travels if t.to_visit != 2])
    folded = solve(split).map
    assert folded.num_places == 2 and folded.place_of[2] == 1
