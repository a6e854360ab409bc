"""A5 has two encodings (asp/topology.lp): the chain labels of the
single-shot program (``a5_walk=0``, linear ground size, with A1, A2 and A3
on) and the walk from each step's segment that the online abducer grounds
(``a5_walk=1``). They must admit exactly the same candidate maps: every
example, with the switches that change which maps A5 has to reject, and
small simulated offices without headings (A7 off: many more candidates for
A5 to judge). The same candidate sets mean the command line, the library
and the online abducer agree (tests/test_agreement.py checks the first two).
"""
from __future__ import annotations

from pathlib import Path

import pytest
from asp_cases import candidate_maps, switch_consts

from bridge.synthetic.graphrun import simulate
from bridge.synthetic.gridoffice import office

EXAMPLES = Path(__file__).resolve().parent.parent / "asp" / "examples"
LPM_EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")


def _keys(facts: str, **consts: int) -> set[tuple]:
    return {tuple(sorted(m.items())) for m in candidate_maps(facts, **consts)}


def _same(facts: str, **consts: int) -> set[tuple]:
    chain = _keys(facts, a5_walk=0, **consts)
    assert chain == _keys(facts, a5_walk=1, **consts)
    return chain


@pytest.mark.parametrize("name", LPM_EXAMPLES)
@pytest.mark.parametrize("switch", ["", "a7=0", "a6=0", "a4=0"], ids=lambda s: s or "default")
def test_both_encodings_admit_the_same_maps(name: str, switch: str) -> None:
    consts = switch_consts(switch)
    maps = _same((EXAMPLES / f"{name}.lp").read_text(encoding="utf-8"), **consts)
    assert bool(maps) == (name != "inconsistent")


@pytest.mark.parametrize("name", ["aces_route", "around_block"])
def test_a5_rejects_maps_in_both_encodings(name: str) -> None:
    # Without headings A5 is what rejects some maps of these two routes
    # (ACES: 69 maps without A5, 51 with it).
    facts = (EXAMPLES / f"{name}.lp").read_text(encoding="utf-8")
    assert len(_keys(facts, a7=0, a5=0)) > len(_same(facts, a7=0)) > 0


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_both_encodings_admit_the_same_maps_of_small_offices(seed: int) -> None:
    # A 4x4 office explored in full, lengths and headings off: 16-20 maps.
    world, route = office(4, seed)
    facts = simulate(world, [route], seed=seed).obs.to_text()
    assert len(_same(facts, a6=0, a7=0)) > 1


def test_a_circular_corridor_is_rejected_by_both() -> None:
    # Four corridor places in a row, the fourth arriving back at the first
    # along the same direction: a circular path (A5), unless A5 is off.
    lines = []
    for v in range(5):
        lines.append(f"dstate({v},0,midline). dstate({v},1,midline). "
                     f"reverse({v},0,1). reverse({v},1,0).")
        if v < 4:
            lines.append(f"travel({v},0,0).")
    facts = "\n".join(lines) + "\n:- not at_place(4,0,0).\n"
    assert not _same(facts)
    assert _keys(facts, a5=0)
