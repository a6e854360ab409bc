"""Extension P7, the position tie-break (asp/position.lp): conformance.

The case: the exploration of ``tests/data/disambiguation/random-office-4-3004.lp``
up to visit 20, where (as its header says) the preferred map is not unique:
two maps of equal cost swap the two 4-way junctions of visits 8 and 19
(visit 8 at visit 2's place and 19 at visit 3's, the true one, or the other
way round). Each visit is given a position: its true place (the file's
``true_places``) on a 1 m grid plus a few cm that differ by visit. P1 and P2
are made inert (``pos_near=0``, ``pos_far=10000``, ``pos_drift=0``: no two
visits coincide, none are 100 m apart), so only P7 is left to use them.

- Off (``pos_tiebreak=0``, the default): both maps are optimal.
- On: the map whose revisits lie nearer their place's earlier visits, the
  true one, is the one optimum, on the command line, single-shot and online;
  and the library still says "not unique" with the same candidate count,
  since the tie is judged on the levels above P7's.
- Off, every answer is the one of the encoding without the P7 block.
"""
from __future__ import annotations

import json
import re
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from bridge.abduce.abducer import solve
from bridge.abduce.online import abduce_online
from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import parse_text

SOURCE = Path(__file__).parent / "data" / "disambiguation" / "random-office-4-3004.lp"
LAST = 20
INERT = {"position": 1, "pos_near": 0, "pos_far": 10000, "pos_drift": 0}
TRUE_JUNCTIONS = {8: 2, 19: 3}      # visit: the earlier visit whose place it is at
SWAPPED = {8: 3, 19: 2}


def _positions(text: str, last: int) -> str:
    """position/3 of visits 0..last: the true place on a 1 m grid, plus 7 and 3 cm per visit."""
    true = [int(t) for t in re.search(r"true_places ([\d ]+)", text).group(1).split()]
    return "".join(f"position({v},{t % 4 * 1000 + 7 * v},{t // 4 * 1000 + 3 * v}).\n"
                   for v, t in enumerate(true[:last + 1]))


def _case() -> str:
    """The facts of visits 0..LAST (travels between them), with positions."""
    text = SOURCE.read_text()
    keep = []
    for line in text.splitlines():
        m = re.match(r"(\w+)\((\d+),", line)
        if m and (int(m.group(2)) > LAST or (m.group(1).startswith("travel") and int(m.group(2)) == LAST)):
            continue
        if m:
            keep.append(line)
    return "\n".join(keep) + "\n" + _positions(text, LAST)


CASE = _case()


def _clingo(facts: str, entry: Path, *args: str) -> dict:
    with tempfile.NamedTemporaryFile("w", suffix=".lp", delete=False) as handle:
        handle.write(facts)
    consts = [a for k, v in INERT.items() for a in ("-c", f"{k}={v}")]
    proc = subprocess.run([sys.executable, "-m", "clingo", str(entry), handle.name, "--outf=2", *consts,
                           *args], capture_output=True, text=True, timeout=120)
    Path(handle.name).unlink()
    return json.loads(proc.stdout)


def _optimal_places(data: dict) -> list[dict[int, int]]:
    witnesses = data["Call"][0].get("Witnesses", [])
    best = witnesses[-1]["Costs"]
    out = []
    for w in witnesses[-data["Models"]["Optimal"]:]:
        if w["Costs"] == best:
            out.append({int(v): int(p) for v, p in re.findall(r"^place\((\d+),(\d+)\)$", "\n".join(w["Value"]), re.M)})
    return out


def _junctions(place_of: dict[int, int]) -> dict[int, int]:
    return {v: place_of[v] for v in TRUE_JUNCTIONS}


def test_tiebreak_bites_on_the_command_line() -> None:
    args = ("--opt-mode=optN", "-n", "0")
    off = _optimal_places(_clingo(CASE, ASP_DIR / "ssh.lp", *args))
    on_data = _clingo(CASE, ASP_DIR / "ssh.lp", *args, "-c", "pos_tiebreak=1")
    on = _optimal_places(on_data)
    assert sorted(list(_junctions(p).items()) for p in off) == sorted(
        [list(TRUE_JUNCTIONS.items()), list(SWAPPED.items())])
    assert [_junctions(p) for p in on] == [TRUE_JUNCTIONS]
    # One more cost level, below the others; the levels above are unchanged.
    assert on_data["Models"]["Costs"][:-1] == _clingo(CASE, ASP_DIR / "ssh.lp", *args)["Models"]["Costs"]


def test_candidate_count_is_the_same_on_and_off_on_the_command_line() -> None:
    args = ("--opt-mode=ignore", "-n", "0", "-q")
    off = _clingo(CASE, ASP_DIR / "ssh.lp", *args)["Models"]["Number"]
    on = _clingo(CASE, ASP_DIR / "ssh.lp", *args, "-c", "pos_tiebreak=1")["Models"]["Number"]
    assert on == off > 2


def test_tiebreak_bites_on_the_library_path_and_keeps_the_tie() -> None:
    obs = parse_text(CASE)
    off = solve(obs, count=True, consts=INERT)
    on = solve(obs, count=True, consts={**INERT, "pos_tiebreak": 1})
    assert not off.unique and len(off.optimal) == 2
    assert {tuple(_junctions(m.place_of).items()) for m in off.optimal} == {
        tuple(TRUE_JUNCTIONS.items()), tuple(SWAPPED.items())}
    assert _junctions(on.map.place_of) == TRUE_JUNCTIONS
    # Judged above the tie-break: still two maps, still not unique, same count.
    assert not on.unique and len(on.optimal) == 2
    assert _junctions(on.optimal[1].place_of) == SWAPPED
    assert on.candidates == off.candidates > 2
    assert on.priority[-1] == -1 and on.cost[:-1] == off.cost


def test_tiebreak_bites_online() -> None:
    obs = parse_text(CASE)
    visits = [obs.for_visit(v) for v in obs.visits()]
    off = abduce_online(visits, count=True, out=None, consts=INERT)
    on = abduce_online(visits, count=True, out=None, consts={**INERT, "pos_tiebreak": 1})
    assert not on.cuts and _junctions(on.result.map.place_of) == TRUE_JUNCTIONS
    assert not on.result.unique and not off.result.unique
    assert on.counts == off.counts


def test_a_unique_map_stays_unique_with_the_tiebreak() -> None:
    # The full exploration: its last two travels told the maps apart.
    text = SOURCE.read_text()
    facts = text + _positions(text, 10 ** 6)
    on = solve(parse_text(facts), count=True, consts={**INERT, "pos_tiebreak": 1})
    off = solve(parse_text(facts), count=True, consts=INERT)
    assert on.unique and off.unique and on.map.place_of == off.map.place_of
    assert on.candidates == off.candidates


def _entry_without_p7(tmp: Path) -> Path:
    """A copy of asp/ with position.lp cut before the P7 block."""
    for f in ASP_DIR.glob("*.lp"):
        text = f.read_text()
        if f.name == "position.lp":
            text = text[:text.index("% P7 tie-break")]
        (tmp / f.name).write_text(text)
    return tmp / "ssh.lp"


EXAMPLES = sorted(p.stem for p in (ASP_DIR / "examples").glob("*.lp") if not p.stem.startswith("views"))


@pytest.mark.parametrize("name", EXAMPLES + ["tie"])
def test_switch_off_leaves_every_answer_unchanged(name: str, tmp_path: Path) -> None:
    facts = CASE if name == "tie" else (ASP_DIR / "examples" / f"{name}.lp").read_text()
    bare = _entry_without_p7(tmp_path)
    for args in (("-n", "0", "--opt-mode=ignore"), ("-n", "0", "--opt-mode=optN", "--quiet=1")):
        def answers(entry: Path) -> list[tuple[str, ...]]:
            return sorted(tuple(sorted(w["Value"])) + (str(w.get("Costs")),)
                          for w in _clingo(facts, entry, *args)["Call"][0].get("Witnesses", []))
        assert answers(ASP_DIR / "ssh.lp") == answers(bare)
