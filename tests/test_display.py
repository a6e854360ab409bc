"""asp/display.lp (issue 12): the shown atoms of SPEC section 4 without a
closure over node pairs, checked against the closure it replaces.

``tests/data/asp/display_closure.lp`` is the display of the landed code
(``linked/5``, the closure over every pair of nodes, with its A4
constraint). Both are run on the same axioms, through the same entry
``asp/ssh.lp`` (the closure swapped in for ``display.lp``); every answer set,
as its set of shown atoms, must be the same.
"""
from __future__ import annotations

import re
from pathlib import Path

import clingo
import pytest

from bridge.synthetic.graphrun import simulate
from bridge.synthetic.gridoffice import office

ROOT = Path(__file__).resolve().parent.parent
ASP = ROOT / "asp"
CLOSURE = Path(__file__).resolve().parent / "data" / "asp" / "display_closure.lp"
LPM_EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")


def _entry(display: Path) -> str:
    """asp/ssh.lp with its includes made absolute and display.lp replaced."""
    text = (ASP / "ssh.lp").read_text(encoding="utf-8")
    text = re.sub(r'#include "([a-z_]+\.lp)"\.',
                  lambda m: f'#include "{ASP / m.group(1)}".', text)
    return text.replace(f'#include "{ASP / "display.lp"}".', f'#include "{display}".')


def _answers(display: Path, facts: str, args: list[str]) -> set[frozenset[str]]:
    """Every answer set the arguments ask for, each as its shown atoms."""
    ctl = clingo.Control(["--warn=none", *args])
    ctl.add("base", [], _entry(display))
    ctl.add("base", [], facts)
    ctl.ground([("base", [])])
    out: set[frozenset[str]] = set()
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if "--opt-mode=optN" in args and not model.optimality_proven:
                continue
            out.add(frozenset(str(s) for s in model.symbols(shown=True)))
    return out


def _same(facts: str, args: list[str]) -> set[frozenset[str]]:
    new = _answers(ASP / "display.lp", facts, args)
    old = _answers(CLOSURE, facts, args)
    assert new == old
    return new


SWITCHES = ([], ["-c", "a7=0"], ["-c", "a5=0"], ["-c", "a5=0", "-c", "a4=0"],
            ["-c", "a3=0"], ["-c", "a2=0"])


@pytest.mark.parametrize("name", LPM_EXAMPLES)
@pytest.mark.parametrize("switch", SWITCHES, ids=lambda s: "-".join(s[1::2]) or "default")
def test_every_candidate_map_shows_the_same_atoms(name: str, switch: list[str]) -> None:
    facts = (ASP / "examples" / f"{name}.lp").read_text(encoding="utf-8")
    answers = _same(facts, ["-n", "0", "--opt-mode=ignore", *switch])
    if name == "inconsistent":
        assert not answers or switch
    else:
        assert answers
        assert all(any(a.startswith("on_path(") for a in ans) for ans in answers)


def _twisted_route() -> str:
    """Four visits of one star whose reverse pairs are neighbours, (0,1) and
    (2,3): a rotation by one maps a reverse pair onto no reverse pair, which
    only A1 rules out."""
    stars = "".join(f"dstate({v},{i},midline). " for v in range(4) for i in range(4))
    reverses = "".join(f"reverse({v},0,1). reverse({v},1,0). reverse({v},2,3). reverse({v},3,2). "
                       for v in range(4))
    return stars + reverses + "travel(0,1,0). travel(1,2,0). travel(2,3,3)."


def test_with_a1_off_both_observations_of_a_travel_spread_the_classes() -> None:
    # display.lp spreads the classes through the observed travel alone
    # (dn_way) only when A1 and A3 make the implied observation its
    # reverse; with A1 off a rotation may map a reverse pair onto none, and
    # the implied observation joins other fragments (this case shows other
    # atoms than the closure if the observed travel alone is used).
    args = ["-n", "0", "--opt-mode=ignore", "-c", "a1=0", "-c", "a7=0"]
    assert len(_same(_twisted_route(), args)) > 1


@pytest.mark.parametrize("name", ("tmaze", "around_block", "two_robots"))
def test_preferred_maps_with_misperception_show_the_same_atoms(name: str) -> None:
    # With misperception on a star aligned by a fragment may not map reverse
    # pairs onto reverse pairs either: both observations are used.
    facts = (ASP / "examples" / f"{name}.lp").read_text(encoding="utf-8")
    answers = _same(facts, ["-n", "0", "--opt-mode=optN", "-c", "misperception=1"])
    assert answers and all(any(a.startswith("on_path(") for a in ans) for ans in answers)


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_preferred_maps_of_small_offices_show_the_same_atoms(seed: int) -> None:
    world, route = office(3, seed)
    facts = simulate(world, [route[:16]], seed=seed).obs.to_text()
    answers = _same(facts, ["-n", "0", "--opt-mode=optN"])
    assert answers


def test_a_class_facing_both_ways_shows_both_directions() -> None:
    # A corridor place whose travel arrives back on its own reverse: with A4
    # and A5 off the map exists and its one class holds each node both ways.
    facts = ("dstate(0,0,midline). dstate(0,1,midline). reverse(0,0,1). reverse(0,1,0)."
             "travel(0,0,0). dstate(1,0,midline). dstate(1,1,midline). reverse(1,0,1)."
             "reverse(1,1,0). :- not place(1,0). :- not rotation(1,1).")
    answers = _same(facts, ["-n", "0", "--opt-mode=ignore", "-c", "a4=0", "-c", "a5=0"])
    (answer,) = answers
    assert {"on_path(0,0,(0,0),pos)", "on_path(0,0,(0,0),neg)",
            "on_path(0,1,(0,0),pos)", "on_path(0,1,(0,0),neg)"} <= answer


@pytest.mark.parametrize("name", ("tmaze", "aces_route", "two_robots"))
def test_display_paths_off_leaves_out_on_path_and_nothing_else(name: str) -> None:
    # -c display_paths=0 (extension, for speed on large maps): the same
    # candidate maps, the same place/rotation/segment atoms, no on_path/4.
    facts = (ASP / "examples" / f"{name}.lp").read_text(encoding="utf-8")
    args = ["-n", "0", "--opt-mode=ignore"]
    full = _answers(ASP / "display.lp", facts, args)
    short = _answers(ASP / "display.lp", facts, [*args, "-c", "display_paths=0"])
    assert full and len(short) == len(full)
    assert short == {frozenset(a for a in ans if not a.startswith("on_path(")) for ans in full}
    assert not any(a.startswith("on_path(") for ans in short for a in ans)
