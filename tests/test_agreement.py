"""The command line and the library agree (issue 12): for every example and
every axiom switch, ``python -m clingo asp/ssh.lp FACTS.lp`` and
``bridge.abduce.abducer.solve`` give the same preferred map, the same
uniqueness and the same number of candidate maps. A5 implies A4 (with A1,
A2 and A3 on), shown on the command line's own path classes.

The switches that blow the candidate space up (A1 or A2 off on the ACES
route) count to a cap; both sides must then agree that the cap is reached.
"""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from asp_cases import switch_consts

from bridge.abduce.abducer import solve
from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import parse_file

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")
SWITCHES = ("", *(f"a{i}=0" for i in range(1, 8)))
FAST = ("", "a4=0", "a5=0", "a7=0")
CAP = 300


def _clingo(path: Path, switch: str, *args: str) -> dict:
    """One run of the command line, its JSON output."""
    cmd = [sys.executable, "-m", "clingo", str(ASP_DIR / "ssh.lp"), str(path), "--outf=2",
           "--warn=none", *(["-c", switch] if switch else []), *args]
    done = subprocess.run(cmd, capture_output=True, text=True, cwd=ROOT, timeout=300)
    return json.loads(done.stdout)


def _key(atoms: list[str]) -> tuple:
    """A candidate map as SPEC's place/2 and rotation/2 say it: (visit, place, rotation)."""
    place, rotation = {}, {}
    for atom in atoms:
        name, _, rest = atom.partition("(")
        args = [int(x) for x in rest.rstrip(")").split(",")] if name in ("place", "rotation") else []
        if name == "place":
            place[args[0]] = args[1]
        elif name == "rotation":
            rotation[args[0]] = args[1]
    return tuple(sorted((v, place[v], rotation[v]) for v in place))


def _command_line(path: Path, switch: str) -> tuple[set[tuple], list[int] | None, int, bool]:
    """Optimal maps, their cost, the candidate count (to CAP) and whether capped."""
    best = _clingo(path, switch, "--opt-mode=optN", "-n", "0")
    optimal: set[tuple] = set()
    cost = None
    if best["Result"] != "UNSATISFIABLE":
        witnesses = best["Call"][-1]["Witnesses"]
        n_opt = best["Models"]["Optimal"]
        optimal = {_key(w["Value"]) for w in witnesses[len(witnesses) - n_opt:]}
        cost = best["Models"]["Costs"]
    counted = _clingo(path, switch, "--opt-mode=ignore", "-n", str(CAP + 1), "-q")
    number = counted["Models"]["Number"]
    return optimal, cost, min(number, CAP), number > CAP


def _agree(name: str, switch: str) -> None:
    path = ASP_DIR / "examples" / f"{name}.lp"
    consts = switch_consts(switch)
    lib = solve(parse_file(str(path)), count=True, cap=CAP, consts=consts)
    optimal, cost, count, capped = _command_line(path, switch)
    assert (lib.candidates, lib.capped) == (count, capped)
    if lib.map is None:
        assert not optimal
        return
    assert list(lib.cost) == cost
    assert {m.key() for m in lib.optimal} <= optimal
    assert lib.unique == (len(optimal) == 1)


@pytest.mark.parametrize("name", EXAMPLES)
@pytest.mark.parametrize("switch", FAST, ids=lambda s: s or "default")
def test_command_line_and_library_agree(name: str, switch: str) -> None:
    _agree(name, switch)


@pytest.mark.slow
@pytest.mark.parametrize("name", EXAMPLES)
@pytest.mark.parametrize("switch", [s for s in SWITCHES if s not in FAST])
def test_command_line_and_library_agree_with_every_switch(name: str, switch: str) -> None:
    _agree(name, switch)


def _faces_both_ways(atoms: list[str]) -> bool:
    signs: dict[str, set[str]] = {}
    for a in atoms:
        if a.startswith("on_path("):
            node, sign = a.split(",(")[0], a.rsplit(",", 1)[1].rstrip(")")
            signs.setdefault(node, set()).add(sign)
    return any(len(s) == 2 for s in signs.values())


@pytest.mark.parametrize("name", EXAMPLES[:4])
@pytest.mark.parametrize("switch", ["", "a6=0", "a7=0"], ids=lambda s: s or "default")
def test_a5_implies_a4_on_every_candidate_map(name: str, switch: str) -> None:
    # With A4 off, A1, A2, A3 and A5 on: no candidate map has a node facing
    # both ways along its path (topology.lp grounds no A4 check then).
    path = ASP_DIR / "examples" / f"{name}.lp"
    args = ["-c", "a4=0", *(["-c", switch] if switch else []), "--opt-mode=ignore", "-n", "0"]
    out = _clingo(path, "", *args)
    witnesses = out["Call"][-1].get("Witnesses", [])
    assert len(witnesses) == out["Models"]["Number"] > 0
    assert not any(_faces_both_ways(w["Value"]) for w in witnesses)


def test_the_a4_check_can_fail(tmp_path: Path) -> None:
    # A corridor place whose travel comes back onto its own reverse: with A4
    # and A5 off a candidate map faces both ways, and the check sees it.
    facts = tmp_path / "loop.lp"
    facts.write_text("dstate(0,0,midline). dstate(0,1,midline). reverse(0,0,1). reverse(0,1,0). "
                     "travel(0,0,0). dstate(1,0,midline). dstate(1,1,midline). reverse(1,0,1). "
                     "reverse(1,1,0).\n")
    loose = _clingo(facts, "", "-c", "a4=0", "-c", "a5=0", "--opt-mode=ignore", "-n", "0")
    assert any(_faces_both_ways(w["Value"]) for w in loose["Call"][-1]["Witnesses"])
    strict = _clingo(facts, "", "-c", "a5=0", "--opt-mode=ignore", "-n", "0")
    assert not any(_faces_both_ways(w["Value"]) for w in strict["Call"][-1]["Witnesses"])
