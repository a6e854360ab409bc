"""``python -m bridge explore``: explore a simulated world online, write
facts.lp, map.json (SPEC section 6) and pictures into the output folder."""
from __future__ import annotations

import argparse
import os
import sys
import time

from bridge.abduce.online import OnlineRun
from bridge.abduce.progress import console, finish
from bridge.agents.explore import explore_world
from bridge.agents.robot import ExploreError, star_config
from bridge.cli.common import add_noise_arguments, world_and_noise_or_report
from bridge.cli.interrupt import EXIT_INTERRUPTED, StopRequest
from bridge.cli.team import run_team
from bridge.cli.views import run_views
from bridge.export.underlay import world_underlay
from bridge.report.exports import PageExtras
from bridge.report.layout import Layout
from bridge.report.outputs import OutputFolder, write_outputs
from bridge.report.summary import summary_line
from bridge.report.truth import truth_counts, truth_verdict, visit_true_places
from bridge.report.world_pictures import draw_lpms, draw_patchwork, draw_world


def run_explore(args: argparse.Namespace) -> int:
    if args.robots < 1:
        print(f"input error: --robots {args.robots}: at least one robot explores", file=sys.stderr)
        return 2
    if getattr(args, "misperception", "off") == "on" and (args.robots > 1 or args.mode == "views"):
        print("input error: --misperception on: one robot in lpm mode only", file=sys.stderr)
        return 2
    if args.robots > 1:
        return run_team(args)
    if args.mode == "views":
        return run_views(args)
    loaded = world_and_noise_or_report(args)
    if loaded is None:
        return 2
    world, noise = loaded
    start = time.perf_counter()
    appearance = getattr(args, "appearance", "off")
    print(f"exploring {args.world} (seed {args.seed}"
          + ("" if noise.label() == "default" else f", noise {noise.label()}") + "); one line per visit:")
    out = console(args.max_travels + 1, "visits")
    try:
        with StopRequest() as stop:
            run = explore_world(world, seed=args.seed, max_travels=args.max_travels,
                                cap=args.count_cap, appearance=appearance, stop=stop.reason, out=out,
                                noise=noise, misperception=getattr(args, "misperception", "off") == "on",
                                reread=_reread(args))
    except ExploreError as exc:
        print(f"exploration failed at the start: {exc}", file=sys.stderr)
        return 1
    finally:
        finish(out)
    print(f"stopped: {run.stopped} ({time.perf_counter() - start:.1f} s)")
    online = OnlineRun(obs=run.obs, result=run.results[-1] if run.results else None,
                       counts=run.counts, capped=run.capped, cuts=list(run.cuts), laws_open=run.laws_open)
    if online.result is None or online.result.map is None:
        print("no map: nothing to write", file=sys.stderr)
        return EXIT_INTERRUPTED if run.interrupted else 1
    with StopRequest("finishing the output folder first"):
        data = _write(args, world, run, online, run.consts)
    if run.cuts:
        print(f"trace split at visit(s) {run.cuts} (no map explained them as one trace)")
    verdict = truth_verdict(data["truth"], (data["num_places"], data["num_paths"], data["num_segments"]))
    print(summary_line(data, verdict))
    print(f"wrote {args.out}/: facts.lp map.json map.png counts.png world.png patchwork.png lpm_*.png "
          f"map.tmap2.yaml map.graphml index.html (open index.html in a browser)")
    return EXIT_INTERRUPTED if run.interrupted else 0


def _write(args: argparse.Namespace, world, run, online: OnlineRun, consts) -> dict:
    """Every output of the run, staged and then renamed into ``args.out``."""
    with OutputFolder(args.out) as folder:
        truth = truth_counts(world)
        data = write_outputs(online, folder.staging, truth=truth,
                             title=f"{args.world}: preferred map, relaxed layout",
                             constants=consts, interrupted=run.interrupted,
                             place_of_visit=visit_true_places(world, [v.true_xy for v in run.visits])
                             if truth else None,
                             centres={rec.visit: rec.center for rec in run.visits},
                             pictures=lambda layout, into: _pictures(world, run, online, layout, into))
    return data


def _pictures(world, run, online: OnlineRun, layout: Layout, folder: str) -> PageExtras:
    """world.png, patchwork.png and lpm_*.png into ``folder``; what the viewer
    draws under the map (the walls and the odometry path) and beside it."""
    draw_world(world, run, os.path.join(folder, "world.png"))
    draw_patchwork(run, online.result.map, layout, os.path.join(folder, "patchwork.png"), star_config())
    draw_lpms(run, online.result.map, folder, star_config())
    under = world_underlay(world.walls, run.robot.odom_trajectory,
                           "the world's walls and the robot's odometry path (drift included)")
    return PageExtras(under, "world.png", "the world with its true places T<id> and the robot's true path")


def register(sub) -> None:
    p = sub.add_parser(
        "explore", help="explore a simulated world online",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Drive the simulated robot through a world by its control laws; every fact comes\n"
                    "from perception on its scans and odometry, the map from the online abducer.\n\n"
                    "Reads: a world (built-in name: aces, tmaze, around-the-block, aliased-office,\n"
                    "random-office:SIZE:SEED; a JSON world file; or a ROS map_server .yaml).\n"
                    "Writes into --out: facts.lp, map.json, map.png, counts.png, world.png, patchwork.png,\n"
                    "lpm_<place>.png, map.tmap2.yaml, map.graphml and index.html (the map viewer).",
        epilog="example:\n  ssh-abducer explore --world aces --out out/aces\n"
               "  ssh-abducer explore --world aces --robots 3 --appearance soft --out out/team")
    p.add_argument("--world", required=True, help="built-in world (aces, tmaze, ...), JSON file or ROS .yaml")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--mode", choices=["lpm", "views"], default="lpm")
    p.add_argument("--robots", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--start", choices=["dispersed", "same"], default="dispersed",
                   help="with --robots N > 1: robots start at N different places or at one")
    p.add_argument("--kidnap", metavar="ROBOT:TRAVELS", default=None,
                   help="with --robots: move robot ROBOT without notice after TRAVELS travels "
                        "(TRAVELS 'random': 1 to 4, drawn from the seed)")
    p.add_argument("--kidnap-to", choices=["different", "same"], default="different",
                   help="kidnap to a place whose star differs in size (default) or has the same size")
    p.add_argument("--appearance", choices=["off", "hard", "soft"], default="off",
                   help="also use a panoramic camera: looks-the-same as a constraint or a "
                        "preference (extension A9; default off)")
    p.add_argument("--views", choices=["laser", "camera"], default="laser",
                   help="with --mode views: views from the laser star (left/ahead/right open) "
                        "or from the panoramic camera's radial edges")
    add_noise_arguments(p)
    p.add_argument("--max-travels", type=int, default=150,
                   help="the hard travel budget (one robot: also 3 travels per segment and unexplored "
                        "dstate of the preferred map; a run it ends says so)")
    p.add_argument("--misperception", choices=["on", "off"], default="off",
                   help="let the abducer judge observations wrong (asp/misperception.lp); "
                        "one robot, laser mode")
    p.add_argument("--reread", choices=["on", "off"], default=None,
                   help="one robot: before splitting the trace, let the abducer judge one control law of "
                        "the latest visits misread (kind M1o; default: bridge.agents.explore.REREAD, on)")
    p.add_argument("--count-cap", type=int, default=100_000)
    p.set_defaults(run=run_explore)


def _reread(args: argparse.Namespace) -> bool | None:
    """``--reread`` as explore_world takes it (None: the explorer's default)."""
    value = getattr(args, "reread", None)
    return None if value is None else value == "on"

