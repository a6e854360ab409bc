"""The re-read before a trace split (kind M1o) and its guards, on develop
worlds: one row per world and setting.

``PYTHONPATH=. .venv/bin/python benchmarks/dev_reread.py WORLD... --reread on|off [--workers N] [--out CSV]``

Each world is explored as ``bench_heldout.py`` does (one robot, LPM mode,
robot seed 0, the landed noise, 150 travels), with
``bridge.agents.explore.REREAD`` set by ``--reread`` and the guards
(``bridge.agents.rereadguard.REREAD_GUARD``, ``bridge.agents.wayin.WAY_IN_CHECK``)
as their defaults. Beside the run's own ending, ``unguarded`` is the ending
the same final map would have had without either guard (so one run gives
both), ``laws_open`` the visits named ``mp_open`` at the end (empty: the
re-read never fired, and the run is the run with ``--reread off``), and
``worst_way_in`` the largest angle between a visit's way in and its star
(``bridge.agents.wayin.way_in_gap``). Held-out worlds are refused: they are
scored by ``bench_heldout.py`` only (but those the lead gave to
development, :data:`INSPECTED`).
"""
from __future__ import annotations

import argparse
import csv
import os
import sys
from concurrent.futures import ProcessPoolExecutor

from bench_heldout import SETS

from bridge.agents import explore, rereadguard, wayin
from bridge.agents.navigation import STOP_DONE
from bridge.report.truth import truth_counts, truth_score, visit_true_places
from sim.worlds import load

COLUMNS = ("world", "reread", "places", "true_places", "correct", "unique", "splits", "done",
           "silent_wrong", "unguarded_done", "unguarded_silent_wrong", "laws_open", "misperceived",
           "worst_way_in", "status", "unguarded")
#: How the two guards' endings start (bridge.agents.rereadguard, bridge.agents.wayin).
GUARD_ENDINGS = ("the preferred map may be wrong: ", "the preferred map may be unfinished: ")
#: Held-out worlds the lead has since inspected and given to development
#: (session 12: FRESH11's wild office that the re-read turned into a wrong
#: map called done).
INSPECTED = {"wild-office:3:13001:3"}
#: The worlds a development run may not explore.
HELD = {w for name, worlds in SETS.items() if name not in ("in-sample", "dev") for w in worlds} - INSPECTED


def _unguarded(result, run) -> str:
    """The ending of ``run``'s final map with both guards off."""
    guard, check = rereadguard.REREAD_GUARD, wayin.WAY_IN_CHECK
    rereadguard.REREAD_GUARD = wayin.WAY_IN_CHECK = False
    try:
        return explore.stop_reason(result, result.map, run.visits, run.obs, run.laws_open)
    finally:
        rereadguard.REREAD_GUARD, wayin.WAY_IN_CHECK = guard, check


def run_one(world_name: str, reread: bool) -> dict:
    """Explore one develop world; its row."""
    world = load(world_name)
    run = explore.explore_world(world, seed=0, max_travels=150, count=False, cap=1000, out=None,
                                reread=reread)
    result = run.results[-1] if run.results else None
    row = {"world": world_name, "reread": "on" if reread else "off", "status": run.stopped}
    if result is None or result.map is None:
        return row
    topo = result.map
    score = truth_score(topo, truth_counts(world), visit_true_places(world, [v.true_xy for v in run.visits]))
    done = run.stopped.startswith(STOP_DONE)
    guarded = run.stopped.startswith(GUARD_ENDINGS)
    unguarded = _unguarded(result, run) if guarded else run.stopped
    ungdone = unguarded.startswith(STOP_DONE)
    gaps = [g for g in (wayin.way_in_gap(r.star, r.arrival_heading) for r in run.visits) if g is not None]
    wrong = not score["correct"]
    return row | {"places": topo.num_places, "true_places": score["num_places"], "correct": score["correct"],
                  "unique": result.unique, "splits": len(run.cuts), "done": done,
                  "silent_wrong": wrong and result.unique and done, "unguarded_done": ungdone,
                  "unguarded_silent_wrong": wrong and result.unique and ungdone,
                  "laws_open": " ".join(map(str, run.laws_open)),
                  "misperceived": " ".join(m.atom() for m in topo.misperceived),
                  "worst_way_in": round(max(gaps, default=0.0)), "unguarded": unguarded}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("worlds", nargs="+")
    ap.add_argument("--reread", choices=("on", "off"), required=True)
    ap.add_argument("--workers", type=int, default=1)
    ap.add_argument("--out", default="out/dev_reread.csv")
    args = ap.parse_args(argv)
    held = sorted(set(args.worlds) & HELD)
    if held:
        print(f"dev_reread: {held}: held-out worlds are scored by bench_heldout.py only", file=sys.stderr)
        return 2
    os.makedirs(os.path.dirname(args.out) or ".", exist_ok=True)
    with open(args.out, "w", newline="", encoding="utf-8") as f:
        writer = csv.DictWriter(f, COLUMNS)
        writer.writeheader()
        with ProcessPoolExecutor(args.workers) as pool:
            for row in pool.map(run_one, args.worlds, [args.reread == "on"] * len(args.worlds)):
                writer.writerow(row)
                f.flush()
                print(f"{row['world']}: {row.get('places')}/{row.get('true_places')} correct "
                      f"{row.get('correct')} unique {row.get('unique')} splits {row.get('splits')} "
                      f"open [{row.get('laws_open', '')}] way-in {row.get('worst_way_in')}: {row['status'][:90]}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
