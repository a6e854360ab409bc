"""The Python abducer: incremental solving agrees with single-shot after every
visit, grounds each visit once, counts candidates, splits traces; and the
example files give the answers asp/README.md states."""
from __future__ import annotations

import pytest
from asp_cases import crossing, run_clingo

from bridge.abduce.abducer import IncrementalAbducer, solve
from bridge.abduce.program import ASP_DIR
from bridge.facts.schema import Observations, parse_file, parse_text
from bridge.synthetic.examples import examples

EXAMPLE_NAMES = ["tmaze", "around_block", "two_robots", "aces_route"]


def _load(name: str) -> Observations:
    return parse_file(str(ASP_DIR / "examples" / f"{name}.lp"))


def _prefix(obs: Observations, last: int) -> Observations:
    """The facts known online once visit ``last`` has been added."""
    out = Observations()
    for v in obs.visits():
        if v > last:
            break
        part = obs.for_visit(v)
        for name in ("dstates", "reverses", "travels", "lengths", "headings"):
            getattr(out, name).extend(getattr(part, name))
    return out


@pytest.mark.parametrize("name", EXAMPLE_NAMES)
def test_incremental_matches_single_shot_after_every_visit(name: str) -> None:
    obs = _load(name)
    online = IncrementalAbducer()
    for v in obs.visits():
        step = online.add_visit(obs.for_visit(v))
        count, _ = online.count()
        whole = solve(_prefix(obs, v), count=True)
        assert step.cost == whole.cost, f"visit {v}"
        assert step.unique == whole.unique, f"visit {v}"
        if whole.unique:
            assert step.map.key() == whole.map.key(), f"visit {v}"
        assert count == whole.candidates, f"visit {v}"


def test_each_visit_is_ground_once_and_nothing_earlier_again() -> None:
    obs = _load("aces_route")
    online = IncrementalAbducer()
    for v in obs.visits():
        online.add_visit(obs.for_visit(v), solve=False)
    log = online.ground_log
    assert log[0] == [("base", ())]
    assert log[1:] == [[(f"obs_{v}", ()), ("step", (v,))] for v in obs.visits()]
    parts = [p for call in log for p in call]
    assert len(parts) == len(set(parts))


def test_visits_must_come_in_order_one_at_a_time() -> None:
    obs = _load("tmaze")
    online = IncrementalAbducer()
    online.add_visit(obs.for_visit(0))
    online.add_visit(obs.for_visit(1))
    with pytest.raises(ValueError, match="in order"):
        online.add_visit(obs.for_visit(1))
    with pytest.raises(ValueError, match="exactly one visit"):
        online.add_visit(obs)


def test_cut_starts_a_new_trace_after_a_kidnapping() -> None:
    obs = _load("inconsistent")
    online = IncrementalAbducer()
    results = [online.add_visit(obs.for_visit(v)) for v in obs.visits()]
    assert results[1].map is not None and results[2].map is None
    fixed = online.cut(2)
    assert fixed.map is not None and fixed.map.num_places == 3
    assert fixed.map.place_of[2] == 2


def test_candidate_count_cap() -> None:

    obs = parse_text(crossing(0) + crossing(1) + crossing(2))
    assert solve(obs, count=True).candidates == 29
    capped = solve(obs, count=True, cap=10)
    assert capped.candidates == 10 and capped.capped


@pytest.mark.parametrize("name, places, paths, segments, candidates", [
    ("tmaze", 4, 2, 3, 1),
    ("around_block", 4, 4, 4, 2),
    ("two_robots", 5, 2, 4, 2),
    ("aces_route", 9, 6, 12, 16),
])
def test_examples_give_their_documented_answers(name, places, paths, segments, candidates) -> None:
    result = solve(_load(name), count=True)
    assert result.unique
    topo = result.map
    assert (topo.num_places, topo.num_paths, topo.num_segments) == (places, paths, segments)
    assert result.candidates == candidates


def test_generated_examples_are_up_to_date() -> None:
    for ex in examples():
        text = (ASP_DIR / "examples" / f"{ex.name}.lp").read_text()
        assert ex.run.obs.to_text() in text, f"run `python -m bridge.synthetic.examples` ({ex.name})"


def test_clingo_command_line_counts_and_prefers() -> None:
    out = run_clingo(str(_example_path("around_block")), "-n", "0", "--opt-mode=ignore")
    assert "Models       : 2" in out
    out = run_clingo(str(_example_path("aces_route")))
    assert "OPTIMUM FOUND" in out
    assert out.count("place(") >= 15
    out = run_clingo(str(_example_path("inconsistent")))
    assert "UNSATISFIABLE" in out


def _example_path(name: str):
    return ASP_DIR / "examples" / f"{name}.lp"
