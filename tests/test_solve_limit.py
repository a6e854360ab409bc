"""Issue 13, session 11: no exploration may hang (``bridge/agents/solvelimit.py``).

The explorers' abducer stops each solve after a number of conflicts (clasp's
solve-limit). Facts: the ACES grid (nine alike 4-way junctions) walked round
every corridor twice without odometric drift; unbounded, its solves take 0-3
conflicts each: visit 8's two, visit 16's three (since session 14's ``a2_own``
took the search another way; a limit of 3 stops visit 16, 4 none).
"""
from __future__ import annotations

import io

import pytest

from benchmarks.bench_heldout import ending
from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.online import add_visit_online
from bridge.agents import solvelimit
from bridge.agents.explore import explore_world
from bridge.agents.solvelimit import STOP_SOLVE_LIMIT, solve_limit_reason
from bridge.agents.team.loop import explore_team
from bridge.agents.views import explore_views_world
from bridge.report.mapjson import map_json
from bridge.report.summary import summary_line
from bridge.sweep.run import run_task
from bridge.sweep.tasks import Task
from bridge.synthetic.acesgrid import aces_grid
from bridge.synthetic.graphrun import route_facts
from sim.worlds import load

ROUTE = (1, 0, 3, 4, 1, 2, 5, 4, 3, 6, 7, 4, 5, 8, 7, 6, 3, 0, 1, 4, 7, 8, 5, 2, 1)


def _online(limit: int | None, out=None) -> list:
    """(visit, result, split) of each visit added online under ``limit``, up to the first limited one."""
    obs = route_facts(aces_grid(), ROUTE, drift_deg_per_travel=0.0)
    abducer = IncrementalAbducer(search=(), conflicts=limit)     # clasp's default search (bb), as measured
    steps = []
    for v in obs.visits():
        result, _, split = add_visit_online(abducer, obs.for_visit(v), count=True, cap=1000, out=out)
        steps.append((v, result, split))
        if result.limited:
            break
    return steps


def test_a_limit_no_solve_reaches_changes_nothing() -> None:
    free, bounded = _online(None), _online(8)     # twice the most any step takes
    assert len(free) == len(bounded) == len(ROUTE)
    for (v, a, _), (w, b, split) in zip(free, bounded):
        assert v == w and not b.limited and not split
        assert (a.map.place_of, a.unique, a.cost, a.candidates, a.capped) == \
               (b.map.place_of, b.unique, b.cost, b.candidates, b.capped)
    assert free[-1][1].map.num_places == 9 and free[-1][1].unique


def test_a_solve_the_limit_stops_says_so_and_splits_no_trace() -> None:
    out = io.StringIO()
    steps = _online(2, out)
    v, result, split = steps[-1]
    assert v == 8 and result.limited and not split and not result.unique
    assert result.map is not None                 # proven optimal or the best so far, never "no map"
    assert "the solve stopped at the conflict limit" in out.getvalue().splitlines()[-1]
    assert "splitting the trace" not in out.getvalue()
    assert all(not r.limited for _, r, _ in steps[:-1])
    reason = solve_limit_reason(v, result, 2)
    assert reason.startswith(f"{STOP_SOLVE_LIMIT} 8 within 2 conflicts")
    data = map_json(result, visits=9, travels=8)
    assert data["solve_limited"] is True and "NOT proven" in summary_line(data)
    free = map_json(_online(None)[8][1], visits=9, travels=8)
    assert "solve_limited" not in free and "NOT proven" not in summary_line(free)


def test_the_explorer_stops_at_a_limited_solve_with_its_reason(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(solvelimit, "SOLVE_CONFLICTS", 0)     # clasp stops before the first model
    run = explore_world(load("tmaze"), seed=0, max_travels=10, count=False, out=None)
    assert len(run.visits) == 1 and run.cuts == []
    assert run.stopped == f"{STOP_SOLVE_LIMIT} 0 within 0 conflicts (the solve limit): no map was found before it"
    row = run_task(Task(0, "tmaze", 0, 1, "lpm", "default", 0.0), max_travels=10)
    assert row["status"] == run.stopped and row.get("done") is None


def test_bench_heldout_counts_the_stop() -> None:
    assert ending(f"{STOP_SOLVE_LIMIT} 74 within 200000 conflicts (the solve limit): x") == \
        "stopped: the solve limit (conflicts)"


def test_teams_and_the_views_mode_stop_the_same_way(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(solvelimit, "SOLVE_CONFLICTS", 0)
    team = explore_team(load("tmaze"), 2, seed=0, max_travels=10, out=None)
    assert team.stopped.startswith(f"{STOP_SOLVE_LIMIT} 0 within 0 conflicts") and team.cuts == []
    views = explore_views_world(load("tmaze"), seed=0, max_travels=10, count=False, count_lpm=False, out=None)
    assert views.stopped.startswith(f"{STOP_SOLVE_LIMIT} 0 within 0 conflicts")


def test_a_limit_clasp_cannot_take_is_refused() -> None:
    with pytest.raises(ValueError, match="conflicts"):
        IncrementalAbducer(conflicts=2**32)
