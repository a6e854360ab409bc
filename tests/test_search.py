"""clasp's search of the abducer (issue 12, session 11): both paths solve
with core-guided optimisation (``bridge.abduce.search.SEARCH``) instead of
clasp's default model-guided descent (``bb``). The search must not change
the answer: the same optimal cost, the same uniqueness, the same number of
candidate maps and, where the optimum is unique, the same preferred map
(among equally good maps which one comes first is the search's), single-shot
and at every online step."""
from __future__ import annotations

import pytest
from asp_cases import assert_same_answers, switch_consts

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.search import SEARCH
from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import parse_file
from bridge.synthetic.graphrun import simulate
from bridge.synthetic.gridoffice import office

EXAMPLES = ("tmaze", "around_block", "two_robots", "aces_route", "inconsistent")
BB = ("--opt-strategy=bb",)


def test_the_abducer_searches_core_guided() -> None:
    abducer = IncrementalAbducer()
    assert abducer.control.configuration.solver.opt_strategy.startswith("usc")
    assert "--opt-strategy=usc" in SEARCH


@pytest.mark.parametrize("switch", ["", "a5=0", "a7=0"])
@pytest.mark.parametrize("name", EXAMPLES)
def test_core_guided_agrees_with_bb(name: str, switch: str) -> None:
    obs = parse_file(str(ASP_DIR / "examples" / f"{name}.lp"))
    consts = switch_consts(switch)
    assert_same_answers(solve(obs, count=True, consts=consts, cap=300),
                        solve(obs, count=True, consts=consts, cap=300, search=BB))


@pytest.mark.parametrize("seed", [0, 1])
def test_online_core_guided_agrees_with_bb_step_by_step(seed: int) -> None:
    # A 4x4 office with its headings and lengths: every step's cost and
    # uniqueness as with bb, and its map wherever the optimum is unique.
    world, route = office(4, seed)
    obs = simulate(world, [route], seed=seed).obs
    cores, bb = IncrementalAbducer(), IncrementalAbducer(search=BB)
    for v in obs.visits():
        a, b = cores.add_visit(obs.for_visit(v)), bb.add_visit(obs.for_visit(v))
        assert (a.cost, a.unique) == (b.cost, b.unique), v
        if b.unique:
            assert a.map.key() == b.map.key(), v
