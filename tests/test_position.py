"""Extension P, visit positions (asp/position.lp): conformance.

The trace of ``asp/examples/around_block.lp`` (four corners of a 20 m square,
visits at places 0 1 2 3 0 1) with each visit's position (cm, the frame of
its odometry), and the loop-closing revisit (visit 4) misread:

- P2 (revisit not recognised): visit 4 reads a door that is not there (an
  extra fragment). As read, the preferred map never closes the loop (6
  places, no misperception); with positions, visit 4 stood where visit 0 did,
  so a new place there costs more than the one misread fragment (M3): the
  loop closes, 4 places.
- P3 (realigned star): visit 4 reads its blocked west as a corridor (a law
  across the classes, which misperception=1 does not explain): matched to
  visit 0 by heading, one misread law.
- P1 (apart): the true loop, but the positions put visits 4 and 5 50 m from
  visits 0 and 1: they are no revisits, and the loop does not close.

Each on the command line and on the library path (single-shot and online);
with ``position=0`` (the default) every SPEC section 2 answer of every
example, and of the cases here, is the one of the encoding without
position.lp.
"""
from __future__ import annotations

import json
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest
from asp_cases import entry_without

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.online import abduce_online
from bridge.abduce.program import ASP_DIR
from bridge.abduce.topomap import Misperceived
from bridge.facts.schema import parse_text

EXAMPLES = sorted(p.stem for p in (ASP_DIR / "examples").glob("*.lp"))
BLOCK = (ASP_DIR / "examples" / "around_block.lp").read_text()
CORNERS = [(0, 0), (2000, 0), (2000, 2000), (0, 2000), (0, 0), (2000, 0)]


def positions(xy) -> str:
    return "".join(f"position({v},{x},{y}).\n" for v, (x, y) in enumerate(xy))


def with_visit_4(laws: list[tuple[int, str]], pairs: list[tuple[int, int]], leave: int) -> str:
    """around_block with visit 4's star replaced (clockwise (heading, law) from the
    arrival, reverse pairs) and the travel out of it leaving along ``leave``."""
    lines = [ln for ln in BLOCK.splitlines()
             if not ln.startswith(("dstate(4,", "reverse(4,", "heading(4,", "travel(4,"))]
    star = [f"dstate(4,{i},{law}). heading(4,{i},{h})." for i, (h, law) in enumerate(laws)]
    star += [f"reverse(4,{i},{j}). reverse(4,{j},{i})." for i, j in pairs]
    return "\n".join(lines + star + [f"travel(4,{leave},0)."]) + "\n"


# Visit 4 with a door to the south-west (225, and its reverse 45): 6 dstates.
DOOR = with_visit_4([(270, "deadend"), (225, "midline"), (180, "deadend"), (90, "midline"),
                     (45, "deadend"), (0, "midline")], [(0, 3), (2, 5), (1, 4)], 5) + positions(CORNERS)
# Visit 4 reading its west (180) as a corridor.
WEST = with_visit_4([(270, "deadend"), (180, "midline"), (90, "midline"), (0, "midline")],
                    [(0, 2), (1, 3)], 3) + positions(CORNERS)
# The true loop, but visits 4 and 5 placed 50 m south of visits 0 and 1.
FAR = BLOCK + positions(CORNERS[:4] + [(0, -5000), (2000, -5000)])
LOOP = {0: 0, 1: 1, 2: 2, 3: 3, 4: 0, 5: 1}
OPEN = {v: v for v in range(6)}

CASES = {  # name: (facts, item expected with position=1, places with position=0, places with 1)
    "P2": (DOOR, "misperceived(4,spurious(1))", OPEN, LOOP),
    "P3": (WEST, "misperceived(4,misread(1))", OPEN, LOOP),
    "P1": (FAR, None, LOOP, OPEN),
}


def clingo_json(facts: str, *args: str, entry: str | None = None) -> dict:
    with tempfile.NamedTemporaryFile("w", suffix=".lp", delete=False) as handle:
        handle.write(facts)
    proc = subprocess.run([sys.executable, "-m", "clingo", entry or str(ASP_DIR / "ssh.lp"), handle.name,
                           "--outf=2", *args], capture_output=True, text=True, timeout=120)
    Path(handle.name).unlink()
    return json.loads(proc.stdout)


def optimal(data: dict) -> list[list[str]]:
    witnesses = data["Call"][0].get("Witnesses", [])
    best = witnesses[-1].get("Costs") if witnesses else None
    return [sorted(w["Value"]) for w in witnesses[-data["Models"].get("Optimal", 1):]
            if w.get("Costs") == best]


def places(answer: list[str]) -> dict[int, int]:
    pairs = (a[6:-1].split(",") for a in answer if a.startswith("place("))
    return {int(v): int(p) for v, p in pairs}


@pytest.mark.parametrize("name", sorted(CASES))
def test_kind_bites_on_the_command_line(name: str) -> None:
    facts, item, before, after = CASES[name]
    args = ("-c", "misperception=1", "--opt-mode=optN", "-n", "0")
    off = optimal(clingo_json(facts, *args))
    on = optimal(clingo_json(facts, *args, "-c", "position=1"))
    assert len(off) == 1 and places(off[0]) == before
    assert len(on) == 1 and places(on[0]) == after
    items = [a for a in on[0] if a.startswith("misperceived(")]
    assert items == ([item] if item else [])


@pytest.mark.parametrize("name", sorted(CASES))
def test_kind_bites_on_the_library_path(name: str) -> None:
    facts, item, before, after = CASES[name]
    obs = parse_text(facts)
    assert solve(obs, consts={"misperception": 1}).map.place_of == before
    result = solve(obs, consts={"misperception": 1, "position": 1})
    assert result.map.place_of == after
    assert [m.atom() for m in result.map.misperceived] == ([item] if item else [])
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=False, out=None,
                        consts={"misperception": 1, "position": 1})
    assert run.result.map.place_of == after and not run.cuts
    assert [m.atom() for m in run.result.map.misperceived] == ([item] if item else [])


def test_a_new_place_where_an_earlier_visit_stood_is_unrecognised() -> None:
    # Visit 4 misread beyond any kind (a star of two dead ends): it cannot be
    # at place 0, so the map pays for a revisit not recognised.
    facts = with_visit_4([(270, "deadend"), (0, "midline")], [(0, 1)], 1) + positions(CORNERS)
    result = solve(parse_text(facts), consts={"misperception": 1, "position": 1})
    assert "misperceived(4,unrecognised)" in [m.atom() for m in result.map.misperceived]


def _entry_without_position() -> str:
    return entry_without("position.lp")


def _answers(facts: str, entry: str, *args: str) -> list[tuple[str, ...]]:
    data = clingo_json(facts, *args, entry=entry)
    return sorted(tuple(sorted(w["Value"])) + (f"cost={w.get('Costs')}",)
                  for w in data["Call"][0].get("Witnesses", []))


SWITCH_OFF = [("example", e) for e in EXAMPLES if not e.startswith("views")] + \
             [("case", c) for c in sorted(CASES)]


@pytest.mark.parametrize("source,name", SWITCH_OFF)
def test_switch_off_leaves_every_answer_unchanged(source: str, name: str) -> None:
    facts = (ASP_DIR / "examples" / f"{name}.lp").read_text() if source == "example" else CASES[name][0]
    bare = _entry_without_position()
    for args in (("-n", "0", "--opt-mode=ignore"), ("-n", "0", "--opt-mode=optN", "--quiet=1"),
                 ("-n", "0", "--opt-mode=optN", "--quiet=1", "-c", "misperception=1")):
        assert _answers(facts, str(ASP_DIR / "ssh.lp"), *args) == _answers(facts, bare, *args)


def test_true_positions_keep_the_preferred_map() -> None:
    # With positions that agree with its map (the loop's corners), around_block's
    # preferred map stays the SPEC's, unique, with nothing misperceived.
    args = ("--opt-mode=optN", "-n", "0")
    off = optimal(clingo_json(BLOCK, *args))
    on = optimal(clingo_json(BLOCK + positions(CORNERS), *args, "-c", "position=1", "-c", "misperception=1"))
    assert [places(a) for a in on] == [places(a) for a in off] == [LOOP]
    assert not [a for a in on[0] if a.startswith("misperceived(")]


def test_replay_writes_positions_and_records_the_switch(tmp_path: Path) -> None:
    # Replay's facts hold one position/3 per visit, and facts.lp records the
    # switch, so `solve facts.lp` solves with it.
    log = Path(__file__).resolve().parent / "data" / "intel-head.log.gz"
    out = tmp_path / "out"
    proc = subprocess.run([sys.executable, "-m", "bridge", "replay", str(log), "--out", str(out)],
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr
    facts = (out / "facts.lp").read_text()
    visits = {ln.split("(")[1].split(",")[0] for ln in facts.splitlines() if ln.startswith("dstate(")}
    placed = {ln.split("(")[1].split(",")[0] for ln in facts.splitlines() if ln.startswith("position(")}
    assert placed == visits and "position=1" in facts.splitlines()[0] and "pos_coincide=1" in facts.splitlines()[0]


def test_every_position_item_reads_as_a_line_and_as_json() -> None:
    # Visit 4 at the corner with its west read as a corridor and one more
    # fragment: P3 names what it matched and what not; each item has a line.
    facts = with_visit_4([(270, "deadend"), (180, "midline"), (90, "midline"), (0, "midline")],
                         [(0, 2), (1, 3)], 3) + positions(CORNERS)
    result = solve(parse_text(facts), consts={"misperception": 1, "position": 1})
    for m in result.map.misperceived:
        assert m.describe().startswith(f"visit {m.visit} ") and m.to_json()["kind"] == m.kind
    for kind in ("unrecognised", "realigned", "missed", "misread"):
        item = Misperceived(4, kind, None if kind == "unrecognised" else 1)
        assert item.describe().startswith("visit 4 ")
    assert Misperceived(4, "missed", 2).to_json() == {"visit": 4, "kind": "missed", "place_dstate": 2}


def test_a_diagnosis_constraint_holds_for_one_solve_only() -> None:
    # IncrementalAbducer.preferred_if (benchmarks/bench_revisits.py --force):
    # around_block with visit 4 kept off visit 0's place has no loop; the
    # next plain solve is the loop again.
    obs = parse_text(BLOCK)
    abducer = IncrementalAbducer()
    for v in obs.visits():
        abducer.add_visit(obs.for_visit(v))
    assert abducer.last.map.place_of == LOOP
    apart = abducer.preferred_if("apart", "same :- at_place(4,P,_), at_place(0,P,_).\n:- same.")
    assert apart.map is not None and apart.map.place_of[4] != 0
    assert abducer.preferred().map.place_of == LOOP
