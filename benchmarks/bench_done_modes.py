"""How team and views runs end, with the checks before done and without them
(issue 13, session 13: :mod:`bridge.agents.donechecks` in every mode).

    PYTHONPATH=. .venv/bin/python benchmarks/bench_done_modes.py [--views] RUN ...

A RUN is ``WORLD,ROBOTS,START,SEED`` for a team (``--views``: ``WORLD,SEED``).
For each: the final map's size, whether it is the true map (SPEC section 6's
partition) and unique, the trace splits, how the run ended, and how it would
have ended without the checks (the team: ``done_reason`` given no visits;
views: the steering map's own reason). The checks are asked only when nothing
is left to travel, so a run's route is the same either way (the views mode's
steering map is also refuted as the one-robot explorer's: that can change a
route, only where a short cycle of it does not close). Develop worlds only
(seeds 3000-3999, the in-sample worlds): never a held-out list.
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from bridge.abduce.views import preferred_view_map  # noqa: E402
from bridge.agents.navigation import STOP_DONE, no_departure_reason  # noqa: E402
from bridge.agents.team.loop import done_reason, explore_team  # noqa: E402
from bridge.agents.views import STOP_VIEWS_DONE, explore_views_world  # noqa: E402
from bridge.report.truth import truth_counts, truth_score, visit_true_places  # noqa: E402
from sim.worlds import load  # noqa: E402


def team_row(spec: str, max_travels: int) -> str:
    """One team run: its table row."""
    name, robots, start, seed = spec.split(",")
    world = load(name)
    began = time.perf_counter()
    run = explore_team(world, int(robots), seed=int(seed), start=start, max_travels=max_travels, cap=1000,
                       out=None)
    result = run.result
    if result is None or result.map is None:
        return f"| {spec} | no map | | | {run.stopped} | |"
    ok = truth_score(result.map, truth_counts(world), run.true_place_of)["correct"]
    unchecked = done_reason(result, int(robots) > 1, run.telling) if run.stopped.startswith(
        ("the preferred map", STOP_DONE)) or "not unique" in run.stopped else run.stopped
    return (f"| {spec} | {result.map.num_places}/{len(world.truth.places)} | {'true' if ok else 'wrong'}"
            f"{', unique' if result.unique else ''} | {len(run.cuts)} | {run.stopped[:90]} | "
            f"{unchecked[:90]} | {time.perf_counter() - began:.0f} |")


def views_row(spec: str, max_travels: int) -> str:
    """One views run: its table row (the steering map's size and truth)."""
    name, seed = spec.split(",")
    world = load(name)
    began = time.perf_counter()
    run = explore_views_world(world, seed=int(seed), max_travels=max_travels, cap=1000, count=False,
                              count_lpm=False, out=None)
    steer = run.steering
    topo = steer.results[-1].map if steer.results else None
    if topo is None:
        return f"| {spec} | no map | | | {run.stopped} | |"
    truth_of = visit_true_places(world, [v.true_xy for v in steer.visits])
    ok = truth_score(topo, truth_counts(world), truth_of)["correct"]
    vm = preferred_view_map(run.obs)
    plain = no_departure_reason(topo)
    unchecked = (STOP_VIEWS_DONE if plain == STOP_DONE else f"the steering map: {plain}") \
        if run.stopped.startswith(("the steering map", STOP_VIEWS_DONE)) else run.stopped
    return (f"| {spec} | {topo.num_places}/{len(world.truth.places)} | {'true' if ok else 'wrong'}"
            f"{', view map unique' if vm is not None and vm.unique else ''} | {len(steer.cuts)} | "
            f"{run.stopped[:90]} | {unchecked[:90]} | {time.perf_counter() - began:.0f} |")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("runs", nargs="+")
    p.add_argument("--views", action="store_true", help="views-mode runs (WORLD,SEED)")
    p.add_argument("--max-travels", type=int, default=150)
    args = p.parse_args(argv)
    print("| run | places (found/true) | map | splits | ended | without the checks | wall s |")
    print("|---|---|---|---|---|---|---|")
    for spec in args.runs:
        print((views_row if args.views else team_row)(spec, args.max_travels), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
