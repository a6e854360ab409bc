"""One sweep task: explore a simulated world in one mode, score it, return a
table row (:data:`bridge.sweep.table.COLUMNS`). A module-level function of
picklable arguments, so that Dask can ship it to any worker.

Scoring is SPEC section 6's (:func:`bridge.report.truth.truth_score`): the
true map only when the visits are grouped as the true places and the counts
agree. An exploration that fails is a row with its error in ``status``,
never a dead sweep.
"""
from __future__ import annotations

import time

from bridge.abduce.views import preferred_view_map
from bridge.agents.explore import explore_world
from bridge.agents.navigation import STOP_DONE, STOP_UNREACHABLE
from bridge.agents.team.loop import explore_team
from bridge.agents.views import STOP_VIEWS_DONE, explore_views_world
from bridge.report.truth import truth_counts, truth_score, visit_true_places
from bridge.report.viewmap import views_map_json
from bridge.sweep.tasks import Task
from sim.worlds import load

#: Stop reasons that say the exploration finished (anything else said it did not).
DONE_PREFIXES = (STOP_DONE, STOP_VIEWS_DONE)


def run_task(task: Task, *, max_travels: int = 150, cap: int = 1000) -> dict:
    """Explore and score one task; the row (wall-clock seconds in ``wall_s``)."""
    begun = time.perf_counter()
    row: dict = {"task": task.index, "world": task.world, "seed": task.seed, "robots": task.robots,
                 "mode": task.mode, "knob": task.knob, "level": task.level}
    try:
        world = load(task.world)
        if task.mode == "views":
            row.update(_views(world, task, max_travels, cap))
        elif task.robots == 1:
            row.update(_one(world, task, max_travels, cap))
        else:
            row.update(_team(world, task, max_travels, cap))
    except Exception as exc:   # one broken exploration is one row, not a dead sweep
        row["status"] = f"error: {type(exc).__name__}: {exc}"[:200]
    row["wall_s"] = round(time.perf_counter() - begun, 2)
    return row


def _row(score: dict, counts, *, unique: bool, splits: int, stopped: str, unreachable: bool,
         visits: int, travels: int, sim_time: float) -> dict:
    """The scored columns of a row."""
    places, paths, segments = counts
    done = stopped.startswith(DONE_PREFIXES)
    wrong = not score["correct"]
    return {"places": places, "paths": paths, "segments": segments,
            "true_places": score["num_places"], "true_paths": score["num_paths"],
            "true_segments": score["num_segments"], "correct": score["correct"],
            "sizes_true": tuple(counts) == (score["num_places"], score["num_paths"], score["num_segments"]),
            "unique": unique, "unique_wrong": unique and wrong, "silent_wrong": unique and wrong and done,
            "splits": splits, "unreachable": unreachable, "done": done, "visits": visits,
            "travels": travels, "sim_time_s": round(sim_time, 1), "status": stopped}


def _one(world, task: Task, max_travels: int, cap: int) -> dict:
    run = explore_world(world, seed=task.seed, max_travels=max_travels, count=False, cap=cap,
                        out=None, noise=task.noise)
    result = run.results[-1] if run.results else None
    if result is None or result.map is None:
        return {"status": run.stopped or "no map", "most_conflicts": run.most_conflicts}
    topo = result.map
    score = truth_score(topo, truth_counts(world), visit_true_places(world, [v.true_xy for v in run.visits]))
    row = _row(score, (topo.num_places, topo.num_paths, topo.num_segments), unique=result.unique,
               splits=len(run.cuts), stopped=run.stopped, unreachable=run.unreachable,
               visits=len(run.visits), travels=len(run.obs.travels), sim_time=run.robot.time)
    return row | {"most_conflicts": run.most_conflicts}


def _team(world, task: Task, max_travels: int, cap: int) -> dict:
    run = explore_team(world, task.robots, seed=task.seed, max_travels=max_travels, cap=cap,
                       out=None, noise=task.noise)
    result = run.result
    if result is None or result.map is None:
        return {"status": run.stopped or "no map"}
    topo = result.map
    score = truth_score(topo, truth_counts(world), run.true_place_of)
    return _row(score, (topo.num_places, topo.num_paths, topo.num_segments), unique=result.unique,
                splits=len(run.cuts), stopped=run.stopped, unreachable=run.unreachable,
                visits=len(run.visits), travels=len(run.obs.travels), sim_time=run.end_time)


def _views(world, task: Task, max_travels: int, cap: int) -> dict:
    run = explore_views_world(world, seed=task.seed, max_travels=max_travels, cap=cap, count=False,
                              count_lpm=False, out=None, noise=task.noise)
    vm = preferred_view_map(run.obs)
    if vm is None:
        return {"status": run.stopped or "no map explains the views"}
    data = views_map_json(run, vm, truth_counts(world))
    return _row(data["truth"], (data["num_places"], data["num_paths"], data["num_segments"]),
                unique=vm.unique, splits=len(data["trace_splits"]), stopped=run.stopped,
                unreachable=STOP_UNREACHABLE in run.stopped, visits=data["visits"], travels=run.travels,
                sim_time=run.steering.robot.time)
