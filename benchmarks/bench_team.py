"""Team exploration figures (issue 6; paper 001, sec. 4, Fig. 7): time to cover
every segment and the repeat coverage rate for 1 to 4 robots, from dispersed
and from the same start, on ``aces`` and a small random office.

Every run is the full simulator -> perception -> shared abducer loop of
:func:`bridge.agents.team.loop.explore_team` (robots in unrelated odometry frames, market
allocation, verification travels across traces). Printed as a markdown table:

- cover s / cover tr: simulated seconds (and team travels) until every true
  segment had been travelled by some robot ("-": never);
- end s: simulated time the run stopped; stop: why ("travel cap (N)": the
  hard cap ``--max-travels``; "travel budget (N)": the budget of the map,
  :func:`bridge.agents.team.verification.team_budget`; N the team's travels);
- repeat % (places): the paper's 100 (N_visit - N_total) / N_total over
  places; repeat % (segs): the same over segments (travels);
- map: places/paths/segments of the final preferred map, "true" when it has
  the true sizes *and* puts every visit at its true place, "unique" when it is
  the only optimal map; lost: robots that dropped out (a travel or
  perception failure).

- appearance: off, or soft / hard (A9 facts from one panoramic camera at
  every arrival); facts: wrong looks_same / wrong looks_different of all.

``.venv/bin/python benchmarks/bench_team.py [--quick] [--seeds 0 1] [--jobs 2]
[--appearance off soft hard] [--worlds aces ...]`` (``PYTHONPATH=.``).
``--quick``: tmaze and around-the-block only.
"""
from __future__ import annotations

import argparse
import sys
import time
from concurrent.futures import ProcessPoolExecutor

from tqdm import tqdm

from bridge.agents.navigation import STOP_DONE
from bridge.agents.team.loop import explore_team
from bridge.agents.team.scoring import score
from bridge.cli.common import load_world
from bridge.facts.appearance import fact_accuracy

WORLDS = ("aces", "random-office:3:11")
QUICK_WORLDS = ("tmaze", "around-the-block")


def one(job: tuple[str, int, str, int, int, str]) -> dict:
    """One team run, scored (in a worker process)."""
    name, robots, start, seed, max_travels, appearance = job
    world = load_world(name)
    began = time.perf_counter()
    try:
        run = explore_team(world, robots, seed=seed, start=start, max_travels=max_travels,
                           appearance=appearance, out=None)
    except Exception as exc:  # a run that crashes is a result too; say what happened
        return {"job": job, "error": f"{type(exc).__name__}: {exc}"}
    s = score(world, run, start)
    acc = fact_accuracy(run.obs, run.true_places())
    facts = "-" if appearance == "off" else (
        f"{acc['same_wrong']}/{acc['same_right'] + acc['same_wrong']} s, "
        f"{acc['different_wrong']}/{acc['different_right'] + acc['different_wrong']} d")
    return {"job": job, "score": s, "lost": sum(1 for m in run.members if m.lost),
            "travels": sum(m.travels for m in run.members),
            "facts": facts, "wall": time.perf_counter() - began}


def row(r: dict) -> str:
    name, robots, start, seed, _, appearance = r["job"]
    if "error" in r:
        return f"| {name} | {robots} | {start} | {seed} | {appearance} | error: {r['error']} |" + " |" * 9
    s = r["score"]
    cover = "-" if s.cover_time is None else f"{s.cover_time:.0f}"
    ctr = "-" if s.cover_travels is None else str(s.cover_travels)
    verdict = ("true" if s.sizes_true and s.partition_true else
               "sizes only" if s.sizes_true else "wrong") + (", unique" if s.unique else "")
    stop = ("done" if s.stopped.startswith(STOP_DONE) else
            f"travel cap ({r['travels']})" if "hard cap" in s.stopped else
            f"travel budget ({r['travels']})" if s.stopped.startswith("stopped after") else
            "stuck" if s.stopped.startswith("no robot") else s.stopped.removeprefix("the preferred map ")[:24])
    return (f"| {name} | {robots} | {start} | {seed} | {appearance} | {cover} | {ctr} | {s.end_time:.0f} | "
            f"{s.node_repeat:.0f} | {s.segment_repeat:.0f} | {s.places}/{s.paths}/{s.segments} "
            f"({'/'.join(map(str, s.truth))}) | {verdict} | {r['facts']} | {r['lost']} | {stop} | {r['wall']:.0f} |")


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--seeds", type=int, nargs="+", default=[0])
    p.add_argument("--robots", type=int, nargs="+", default=[1, 2, 3, 4])
    p.add_argument("--max-travels", type=int, default=40)
    p.add_argument("--jobs", type=int, default=2)
    p.add_argument("--appearance", nargs="+", choices=["off", "soft", "hard"], default=["off"])
    p.add_argument("--worlds", nargs="+", default=None, help="instead of the default worlds")
    p.add_argument("--starts", nargs="+", choices=["dispersed", "same"], default=["dispersed", "same"])
    args = p.parse_args(argv)
    worlds = args.worlds or (QUICK_WORLDS if args.quick else WORLDS)
    jobs = [(w, n, start, seed, args.max_travels, a) for w in worlds for start in args.starts
            for n in args.robots for seed in args.seeds for a in args.appearance]
    began = time.perf_counter()
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        # a progress bar on a terminal (tqdm is silent when stderr is not one)
        results = list(tqdm(pool.map(one, jobs), total=len(jobs), desc="team runs", unit="run",
                            file=sys.stderr, disable=None))
    print("| world | robots | start | seed | appearance | cover s | cover tr | end s | repeat % (places) | "
          "repeat % (segs) | map (truth) | map vs truth | wrong facts | lost | stop | wall s |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in results:
        print(row(r))
    print(f"\n{len(jobs)} runs in {time.perf_counter() - began:.0f} s wall clock", file=sys.stderr)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
