"""``python -m bridge replay LOG_OR_BAG --out DIR``: replay a recorded laser
log (CARMEN) or ROS bag through perception and the online abducer, with the
outputs of ``explore``."""
from __future__ import annotations

import argparse
import os
import sys
import time

from bridge.abduce.online import abduce_online
from bridge.abduce.progress import console, finish
from bridge.cli.interrupt import EXIT_INTERRUPTED, StopRequest
from bridge.facts.errors import describe_errors
from bridge.facts.validate import validate
from bridge.export.underlay import log_underlay
from bridge.replay.inputs import ReplayInput, parse_mount, read_input
from bridge.replay.pictures import draw_replay_lpms
from bridge.replay.replay import draw_run, segmentation_facts
from bridge.report.exports import PageExtras
from bridge.report.outputs import OutputFolder, write_outputs
from bridge.report.summary import summary_line
from perception.runmap import build_run_map
from perception.segment import segment_run


def run_replay(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    try:
        mount = parse_mount(args.laser_mount) if args.laser_mount else None
        records, what = read_input(ReplayInput(args.log, args.scan_topic, args.odom_topic, mount))
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    print(f"{what}; segmenting into visits and travels ...", flush=True)
    seg = segment_run(records)
    obs, notes = segmentation_facts(seg)
    for note in notes:
        print("note: " + note)
    errors = validate(obs)
    if errors:
        print("perception produced facts that break SPEC section 1:\n" + describe_errors(errors),
              file=sys.stderr)
        return 2
    print(f"{len(seg.visits)} visits, {len(obs.travels)} travels "
          f"({time.perf_counter() - start:.1f} s); abducing online:")
    if not seg.visits:
        print("no place neighbourhood found in the log: no map", file=sys.stderr)
        return 1
    out = console(len(obs.visits()), "visits")
    with StopRequest() as stop:
        try:
            run = abduce_online([obs.for_visit(v) for v in obs.visits()], cap=args.count_cap,
                                stop=stop.reason, out=out)
        finally:
            finish(out)
    if run.result is None or run.result.map is None:
        print("no map: nothing to write", file=sys.stderr)
        return EXIT_INTERRUPTED if run.interrupted else 1
    with StopRequest("finishing the output folder first"):
        data = _write(args, records, seg, run)
    if run.cuts:
        print(f"travels: {len(obs.travels)} read off the log, {len(obs.travels) - len(run.obs.travels)} dropped "
              f"where the trace was split (visits {', '.join(map(str, run.cuts))}), "
              f"{len(run.obs.travels)} in facts.lp and map.json")
    print(f"{summary_line(data)} ({time.perf_counter() - start:.1f} s)")
    print(f"wrote {args.out}/: facts.lp map.json map.png counts.png run.png lpm_*.png map.tmap2.yaml "
          f"map.graphml index.html (open index.html in a browser)")
    return EXIT_INTERRUPTED if run.interrupted else 0


def _write(args: argparse.Namespace, records, seg, run) -> dict:
    """Every output of the replay, staged and then renamed into ``args.out``."""
    folder = OutputFolder(args.out)
    try:
        data = write_outputs(run, folder.staging, truth=None, interrupted=run.interrupted,
                             title=f"{os.path.basename(os.path.normpath(args.log))}: preferred map, relaxed layout",
                             centres={v: visit.core_xy for v, visit in enumerate(seg.visits)},
                             pictures=lambda layout, into: _pictures(records, seg, run, into))
    except BaseException:
        folder.discard()
        raise
    folder.commit()
    return data


def _pictures(records, seg, run, folder: str) -> PageExtras:
    """run.png and lpm_*.png into ``folder``; the log's occupancy and path for
    the viewer to draw under the map."""
    draw_run(records, seg, run, folder)
    draw_replay_lpms(records, seg, run.result.map, folder)
    return PageExtras(log_underlay(build_run_map(records), [r.pose[:2] for r in records],
                                   "the log's scans as an occupancy grid, and the laser's path"))


def register(sub) -> None:
    p = sub.add_parser(
        "replay", help="the pipeline over a recorded CARMEN log or ROS bag",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Replay a recorded run through perception and the online abducer.\n\n"
                    "Reads: a CARMEN log (FLASER / ROBOTLASER1 lines, .log or .clf, optionally .gz) or a\n"
                    "ROS bag (ROS 1 .bag; ROS 2 bag directory, .db3 or .mcap) with sensor_msgs/LaserScan\n"
                    "and nav_msgs/Odometry (or tf odom -> base_link).\n"
                    "Writes into --out: facts.lp, map.json, map.png, counts.png, run.png, lpm_<place>.png,\n"
                    "map.tmap2.yaml, "
                    "map.graphml and index.html (the map viewer: open it in a browser).",
        epilog="example:\n  ssh-abducer replay ../shared/data/logs/intel-corrected.log.gz --out out/intel\n"
               "  ssh-abducer replay run.bag --scan-topic /front/scan --odom-topic /odom --out out/run")
    p.add_argument("log", metavar="LOG_OR_BAG", help="CARMEN log or ROS bag")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--scan-topic", default=None,
                   help="bags: the LaserScan topic (default: the bag's only one, or /scan)")
    p.add_argument("--odom-topic", default=None,
                   help="bags: the Odometry topic, or 'tf' for tf odom -> base_link "
                        "(default: the only Odometry topic, or /odom; tf when there is none)")
    p.add_argument("--laser-mount", default=None, metavar="X,Y,YAW[,flip]",
                   help="bags: where the laser sits on the robot (m, m, degrees; flip = upside down) "
                        "when the bag's tf does not say")
    p.add_argument("--count-cap", type=int, default=100_000)
    p.set_defaults(run=run_replay)
