"""Path merging from view sequences (paper 003) against the ASP abducer, on
the same multi-robot traces (issue 6, "Merging paths from view sequences").

Each case is a grid office of :func:`bridge.synthetic.gridoffice.office` and 2 or 3
robots that start at random places (unknown to each other, unrelated odometry
frames) and random-walk a fixed number of travels (no immediate U-turn except
at a dead end; all seeded). :func:`bridge.synthetic.graphrun.simulate` writes their
traces into one fact file. Then:

* ASP: :func:`bridge.abduce.abducer.solve` on the facts; ``map.place_of``.
* PM: :func:`bridge.merge.pathmerge.merge_paths` on the traces' views
  (:func:`bridge.merge.features.view_sequences`); the place of a visit is
  its class of correspondences. "PM+rev" also aligns against the reversed
  reference (our extension; the paper only aligns forwards). "ideal" is
  PM+rev on perfect views (one-hot true place): the ceiling of the method's
  structure, whatever the features.

All scores are over visit pairs *across traces* (u, v of different robots),
the pairs a merge decides. ``same`` is the number of such pairs at one true
place; for each method: ``acc`` the fraction of pairs it gets right (same or
different place), ``P`` / ``R`` the precision and recall of its same-place
pairs against the truth. ``agree`` is the fraction of pairs on which ASP and
PM give the same verdict, ``both`` the fraction of the pairs that either puts
at one place that both do (the Jaccard index of their same-place pairs).
PM never identifies two visits of one trace (the paper's sequences have no
loop closure of their own), so within-trace pairs are left out of the scores.

Usage (from the repository root)::

    PYTHONPATH=. .venv/bin/python benchmarks/bench_pathmerge.py
    PYTHONPATH=. .venv/bin/python benchmarks/bench_pathmerge.py --travels 25 --cases 12
    PYTHONPATH=. .venv/bin/python benchmarks/bench_pathmerge.py --sim aces:2:0 aces:3:0 --travels 40

``--sim``: the traces of team explorations in the pymunk simulator
(``bridge.agents.team.loop.explore_team``, facts from perception, appearance soft while
exploring) instead of random walks on graph offices; ``--travels`` then
bounds the whole team's travels. Each run gives two rows: the ASP abducer
on A1-A7 alone (``appearance=0``) and with the appearance facts (``+a``,
soft); the path-merging columns are the same in both.

Prints one row per case and the means; asserts nothing.
"""
from __future__ import annotations

import argparse
import math
import sys
import time
from itertools import combinations
from pathlib import Path
from typing import NamedTuple, Sequence

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bridge.abduce.abducer import solve  # noqa: E402
from bridge.agents.team.loop import explore_team  # noqa: E402
from bridge.cli.common import load_world  # noqa: E402
from bridge.merge.features import view_sequences  # noqa: E402
from bridge.merge.pathmerge import MergeParams, merge_paths  # noqa: E402
from bridge.synthetic.graphrun import Run, simulate  # noqa: E402
from bridge.synthetic.graphworld import GraphWorld  # noqa: E402
from bridge.synthetic.gridoffice import office  # noqa: E402


class Case(NamedTuple):
    """One benchmark case: office size and seed, number of robots."""

    n: int
    seed: int
    robots: int


class Scores(NamedTuple):
    """Pair scores of one method against the truth (cross-trace pairs)."""

    accuracy: float
    precision: float
    recall: float


def random_walk(world: GraphWorld, start: int, travels: int, rng: np.random.Generator) -> list[int]:
    """A walk of ``travels`` travels from ``start``: a random neighbour each
    time, never straight back unless the place is a dead end."""
    route, previous = [start], None
    for _ in range(travels):
        options = world.neighbours(route[-1])
        onward = [q for q in options if q != previous] or options
        previous = route[-1]
        route.append(int(onward[int(rng.integers(len(onward)))]))
    return route


def make_run(case: Case, travels: int) -> Run:
    """The office of ``case`` and its robots' random walks, simulated."""
    world, _ = office(case.n, case.seed)
    rng = np.random.default_rng(1000 + case.seed)
    starts = rng.choice(len(world.places), size=case.robots, replace=False)
    routes = [random_walk(world, int(s), travels, rng) for s in starts]
    return simulate(world, routes, schedule="round_robin", seed=case.seed)


def cross_pairs(run: Run) -> list[tuple[int, int]]:
    """Every pair of visits of different traces."""
    visits = range(len(run.place_of))
    return [(u, v) for u, v in combinations(visits, 2) if run.trace_of[u] != run.trace_of[v]]


def score(same: Sequence[bool], truth: Sequence[bool]) -> Scores:
    """Accuracy, precision and recall of same-place verdicts (1.0 when undefined)."""
    s, t = np.array(same, dtype=bool), np.array(truth, dtype=bool)
    hits = int((s & t).sum())
    return Scores(float((s == t).mean()), hits / s.sum() if s.sum() else 1.0,
                  hits / t.sum() if t.sum() else 1.0)


def ideal_views(run: Run, visits: Sequence[int]) -> np.ndarray:
    """Perfect perception: each visit's view is the one-hot code of its true place."""
    views = np.zeros((len(visits), len(set(run.place_of))), dtype=bool)
    names = {p: i for i, p in enumerate(sorted(set(run.place_of)))}
    for row, v in enumerate(visits):
        views[row, names[run.place_of[v]]] = True
    return views


def pathmerge_places(run: Run, both_directions: bool, ideal: bool = False) -> dict[int, int]:
    """Visit -> place (smallest visit of its class) by path merging; with
    ``ideal`` on perfect views instead of the star features."""
    seqs = view_sequences(run.obs)
    views = [ideal_views(run, s.visits) if ideal else s.views for s in seqs]
    merged = merge_paths(views, MergeParams(both_directions=both_directions))
    return {seqs[v.sequence].visits[v.index]: seqs[p.sequence].visits[p.index]
            for v, p in merged.place_of.items()}


def run_case(case: Case, travels: int) -> dict[str, object]:
    """Every measurement of one case, as a row."""
    return measure(make_run(case, travels), f"office{case.n} s{case.seed} r{case.robots}")


def sim_team_run(world_name: str, robots: int, seed: int, max_travels: int,
                 appearance: str = "soft") -> Run:
    """The traces of a team exploration in the pymunk simulator
    (:func:`bridge.agents.team.loop.explore_team`: perception's facts, unrelated odometry
    frames, market allocation, appearance facts as ``appearance``) as a
    :class:`Run` whose truth is the true place
    of each visit (a visit at no true place gets a place of its own)."""
    team = explore_team(load_world(world_name), robots, seed=seed, max_travels=max_travels,
                        appearance=appearance, out=None)
    n = len(team.true_place_of)
    place_of = tuple(team.true_places())
    return Run(team.obs, place_of, (0,) * n, tuple(team.robot_of), tuple(math.degrees(m.frame[2])
               for m in team.members), ())


def measure(run: Run, name: str, consts: dict[str, int] | None = None) -> dict[str, object] | None:
    """Every measurement of one run of several traces, as a row named ``name``
    (the ASP abducer solved with ``consts``); None when no two visits of
    different traces exist (a robot dropped out at its start)."""
    pairs = cross_pairs(run)
    if not pairs:
        return None
    truth = [run.place_of[u] == run.place_of[v] for u, v in pairs]
    started = time.perf_counter()
    result = solve(run.obs, consts=consts)
    asp_time = time.perf_counter() - started
    asp = result.map.place_of if result.map else {v: v for v in range(len(run.place_of))}
    started = time.perf_counter()
    pm = pathmerge_places(run, both_directions=False)
    pm_time = time.perf_counter() - started
    pmr = pathmerge_places(run, both_directions=True)
    ideal = pathmerge_places(run, both_directions=True, ideal=True)
    verdicts = {name: [m[u] == m[v] for u, v in pairs]
                for name, m in (("asp", asp), ("pm", pm), ("pmr", pmr), ("ideal", ideal))}
    row: dict[str, object] = {
        "case": name, "visits": len(run.place_of),
        "same": sum(truth), "asp_time": asp_time, "pm_time": pm_time,
        "asp_ok": result.map is not None}
    for name in ("asp", "pm", "pmr", "ideal"):
        row[name] = score(verdicts[name], truth)
    for name in ("pm", "pmr"):
        a, b = np.array(verdicts["asp"]), np.array(verdicts[name])
        row[f"agree_{name}"] = float((a == b).mean())
        union = int((a | b).sum())
        row[f"both_{name}"] = int((a & b).sum()) / union if union else 1.0
    return row


def print_table(rows: list[dict[str, object]]) -> None:
    """One line per case, then the means of every numeric column."""
    head = (f"{'case':<18}{'visits':>7}{'same':>6} | {'ASP acc  P    R':<16}| {'PM acc   P    R':<16}"
            f"| {'PM+rev acc P  R':<16}| {'agree':>6}{'both':>6} {'agreeR':>7}{'bothR':>6} | {'ideal P  R':>10} | {'t_asp':>6}{'t_pm':>6}")
    print(head)
    print("-" * len(head))

    def fmt(s: Scores) -> str:
        return f"{s.accuracy:5.3f} {s.precision:4.2f} {s.recall:4.2f} "

    for r in rows:
        print(f"{r['case']:<18}{r['visits']:>7}{r['same']:>6} | {fmt(r['asp'])}| {fmt(r['pm'])}| {fmt(r['pmr'])}"
              f"| {r['agree_pm']:6.3f}{r['both_pm']:6.2f} {r['agree_pmr']:7.3f}{r['both_pmr']:6.2f} | "
              f"{r['ideal'].precision:5.2f}{r['ideal'].recall:5.2f} | {r['asp_time']:6.2f}{r['pm_time']:6.2f}")
    mean = {k: np.mean([np.array(r[k]) for r in rows], axis=0)
            for k in ("asp", "pm", "pmr", "ideal", "agree_pm", "both_pm", "agree_pmr", "both_pmr", "asp_time", "pm_time")}
    print("-" * len(head))
    print(f"{'mean':<31} | {fmt(Scores(*mean['asp']))}| {fmt(Scores(*mean['pm']))}| {fmt(Scores(*mean['pmr']))}"
          f"| {mean['agree_pm']:6.3f}{mean['both_pm']:6.2f} {mean['agree_pmr']:7.3f}{mean['both_pmr']:6.2f} | "
          f"{mean['ideal'][1]:5.2f}{mean['ideal'][2]:5.2f} | {mean['asp_time']:6.2f}{mean['pm_time']:6.2f}")


def main(argv: Sequence[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--travels", type=int, default=20, help="travels per robot (default 20)")
    parser.add_argument("--cases", type=int, default=8, help="number of cases (default 8)")
    parser.add_argument("--sizes", type=int, nargs="+", default=[3, 4, 5], help="office sizes")
    parser.add_argument("--sim", nargs="+", metavar="WORLD:ROBOTS:SEED", default=None,
                        help="instead of graph offices: team explorations in the pymunk simulator, "
                             "e.g. aces:2:0 random-office:3:11:3:0 (the last two fields are robots, seed)")
    args = parser.parse_args(argv)
    if args.sim:
        rows = []
        for spec in args.sim:
            *world, robots, seed = spec.split(":")
            run = sim_team_run(":".join(world), int(robots), int(seed), args.travels)
            label = f"{':'.join(world)[:10]} r{robots}s{seed}"
            for tag, consts in (("", {"appearance": 0}), ("+a", {"appearance": 2})):
                row = measure(run, (label + tag)[:18], consts)
                if row is None:
                    print(f"{spec}: no visits of two different robots (a robot dropped out)",
                          file=sys.stderr)
                    break
                rows.append(row)
        print(f"path merging vs ASP abducer on simulated team explorations (at most {args.travels} "
              f"travels in all; appearance soft while exploring), scores over cross-trace visit "
              f"pairs; ASP rows: A1-A7 alone, '+a' with the appearance facts (soft)")
        print_table(rows)
        return
    cases = [Case(args.sizes[k % len(args.sizes)], k, 2 + k % 2) for k in range(args.cases)]
    rows = [run_case(c, args.travels) for c in cases]
    print(f"path merging vs ASP abducer: {args.cases} cases, {args.travels} travels per robot, "
          f"scores over cross-trace visit pairs")
    print_table(rows)


if __name__ == "__main__":
    main()
