"""``python -m bridge sweep``: many explorations as Dask tasks, one table, plots.

::

    python -m bridge sweep --worlds random-office:3:2001-2003 --seeds 0-1 \\
        --noise range_noise=0.03,0.1 --noise drop_scans=0.2,0.5 \\
        --robots 1,2 --modes lpm,views --out out/sweep [--scheduler ADDRESS] [--workers N]

Writes ``DIR/results.csv`` (one row per exploration, the same table for the
same arguments), ``DIR/timings.csv`` (wall-clock seconds), ``DIR/noise.png``
(fraction of true maps, unique-but-wrong maps, trace splits, simulated time
against each noise level) and prints the rates per noise level and the level
at which the true-map rate falls below 90 %. Exit 2 on bad arguments.
"""
from __future__ import annotations

import argparse
import os
import sys

from bridge.sweep.engine import INLINE, run_tasks
from bridge.sweep.plots import draw_noise
from bridge.sweep.run import run_task
from bridge.sweep.table import TIMING_COLUMNS, breaking_levels, markdown, rates, to_csv
from bridge.sweep.tasks import MODES, expand, expand_worlds, parse_ints, parse_levels
from sim.worlds import load


def build_tasks(args: argparse.Namespace):
    """The tasks of the arguments; ValueError names a bad one (worlds are loaded once here)."""
    worlds = expand_worlds(args.worlds)
    if not worlds:
        raise ValueError("--worlds: no world given")
    for name in worlds:
        try:
            load(name)
        except (KeyError, ValueError, OSError) as exc:
            raise ValueError(f"--worlds {name!r}: {exc}") from None
    robots = parse_ints(args.team_sizes, "--robots")
    if any(n < 1 for n in robots):
        raise ValueError(f"--robots {args.team_sizes!r}: at least one robot explores")
    modes = [m.strip() for m in args.modes.split(",") if m.strip()]
    return expand(worlds, parse_ints(args.seeds, "--seeds"), parse_levels(args.noise or []), robots, modes)


def run_sweep(args: argparse.Namespace) -> int:
    try:
        tasks = build_tasks(args)
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    where = args.scheduler or f"a local cluster ({args.workers or 'every'} core(s))"
    print(f"sweep: {len(tasks)} explorations on {where}", flush=True)
    rows = run_tasks(tasks, run_task, scheduler=args.scheduler, workers=args.workers,
                     progress=not args.no_progress, max_travels=args.max_travels, cap=args.count_cap)
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "results.csv"), "w", encoding="utf-8") as handle:
        handle.write(to_csv(rows))
    with open(os.path.join(args.out, "timings.csv"), "w", encoding="utf-8") as handle:
        handle.write(to_csv(rows, TIMING_COLUMNS))
    png = draw_noise(rows, os.path.join(args.out, "noise.png"))
    text_rows = [{k: str(v) for k, v in r.items()} for r in rows]
    cols = ("knob", "level", "mode", "robots", "runs", "correct", "unique_wrong", "silent_wrong",
            "split", "unreachable", "sim_time_s")
    print(markdown(rates(text_rows, ("knob", "level", "mode", "robots")), cols))
    for knob, b in breaking_levels(text_rows).items():
        at = "never below 90 %" if b["breaks_at"] is None else f"below 90 % from {b['breaks_at']:g}"
        print(f"{knob}: true maps {at}; below it {b['silent_wrong_below']} of {b['runs_below']} runs "
              "unique-but-wrong without saying so")
    errors = [r for r in rows if str(r.get("status", "")).startswith("error")]
    if errors:
        print(f"{len(errors)} exploration(s) failed: see the status column", file=sys.stderr)
    print(f"wrote {args.out}/: results.csv timings.csv" + (" noise.png" if png else ""))
    return 0


def register(sub) -> None:
    p = sub.add_parser("sweep", help="many explorations (world x seed x noise x robots x mode) on Dask")
    p.add_argument("--worlds", required=True,
                   help="comma list of worlds; numeric fields may be ranges: random-office:3-4:1-5")
    p.add_argument("--seeds", default="0", help="robot seeds: 0,1,4-6 (default 0)")
    p.add_argument("--noise", action="append", metavar="KNOB=V1,V2",
                   help="levels of one noise knob (odometry_drift, range_noise, drop_scans, stop_error), "
                        "the others at their defaults; repeat for more knobs")
    p.add_argument("--robots", dest="team_sizes", default="1", help="team sizes: 1,2 (default 1)")
    p.add_argument("--modes", default="lpm", help=f"comma list of {', '.join(MODES)} (views: one robot)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--scheduler", default=None,
                   help=f"Dask scheduler address of an existing cluster ('{INLINE}': no Dask, in this process)")
    p.add_argument("--workers", type=int, default=None, help="local cluster workers (default: every core)")
    p.add_argument("--max-travels", type=int, default=150, help="the hard travel budget of each exploration")
    p.add_argument("--count-cap", type=int, default=1000)
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(run=run_sweep)
