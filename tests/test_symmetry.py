"""No renaming symmetry to break (issue 12, session 12).

Symmetry breaking among same-star places (a new place may only take the
lowest free name) was a candidate lever for the slow proofs of large
offices. It has nothing to remove: the encoding names every place by its
first visit, at rotation 0 (causal.lp), so the answer sets are already the
candidate maps up to renaming. Two answer sets never differ by a renaming
of places, nor by turning a place's own dstates (a symmetric star): the
place's first visit would then have another rotation than 0. This test
enumerates every answer set of every example (with the switches that
multiply them) and checks exactly that: every place is named by the
smallest of its visits, that visit has rotation 0, and no two answer sets
give the same map in canonical form (places renamed by their first visit,
rotations relative to it), so the count of answer sets is the count of
maps up to isomorphism.
"""
from __future__ import annotations

import pytest

from bridge.abduce.program import ASP_DIR, SHOW, load_program, make_control
from bridge.abduce.topomap import Decoder, TopoMap
from bridge.facts.schema import parse_file

EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route")
SWITCHES = ({}, {"a7": 0}, {"a5": 0})
CAP = 2000


def _maps(name: str, consts: dict[str, int]) -> list[TopoMap]:
    """Every answer set of an example, as maps (at most CAP)."""
    obs = parse_file(str(ASP_DIR / "examples" / f"{name}.lp"))
    ctl = make_control(consts)
    load_program(ctl, online=False, extra=SHOW)
    ctl.add("base", [], obs.to_text())
    ctl.ground([("base", [])])
    ctl.configuration.solve.opt_mode = "ignore"
    ctl.configuration.solve.models = CAP
    decoder = Decoder()
    decoder.add(obs)
    with ctl.solve(yield_=True) as handle:
        return [decoder.decode(model.symbols(shown=True)) for model in handle]


def _canonical(m: TopoMap) -> tuple:
    """The map with each place renamed by its first visit and every rotation
    taken relative to that visit's (what is left when renaming is factored out)."""
    first = {p: min(m.visits_of(p)) for p in m.places}
    out = []
    for v, p in m.place_of.items():
        k = len(m.stars[p])
        out.append((v, first[p], (m.rotation[v] - m.rotation[first[p]]) % k))
    return tuple(sorted(out))


@pytest.mark.parametrize("consts", SWITCHES, ids=lambda c: ",".join(f"{k}={v}" for k, v in c.items()) or "all")
@pytest.mark.parametrize("name", EXAMPLES)
def test_answer_sets_are_the_maps_up_to_renaming(name: str, consts: dict[str, int]) -> None:
    maps = _maps(name, consts)
    assert 0 < len(maps) < CAP
    for m in maps:
        for p in m.places:
            assert min(m.visits_of(p)) == p, "a place is named by its first visit"
            assert m.rotation[p] == 0, "a place's first visit is at rotation 0"
        assert _canonical(m) == m.key()
    assert len({_canonical(m) for m in maps}) == len(maps)
