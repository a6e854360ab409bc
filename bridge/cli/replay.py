"""``python -m bridge replay LOG_OR_BAG --out DIR [--truth FILE]``: replay a
recorded laser log (CARMEN) or ROS bag through perception and the online
abducer, with the outputs of ``explore``; with ``--truth``, score the map
against the log's hand-drawn topological truth."""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

from bridge.abduce.progress import console, finish
from bridge.cli.common import add_log_arguments, read_log_or_report
from bridge.cli.interrupt import EXIT_INTERRUPTED, StopRequest
from bridge.export.underlay import log_underlay
from bridge.replay.pictures import draw_replay_lpms
from bridge.replay.replay import JOINT_STARS, PerceptionError, draw_run, replay_consts, replay_records
from bridge.replay.truth import score_line, score_replay, truth_for_matched, visit_poses
from bridge.report.exports import PageExtras
from bridge.report.outputs import OutputFolder, write_outputs
from bridge.report.summary import misperceived_lines, summary_line
from perception.logtruth import TruthFormatError, load_truth
from perception.runmap import build_run_map
from perception.segconfig import DETECTORS

MAX_NOTES_SHOWN = 12
#: Scan matching before perception (perception.scanmatch). The develop logs chose
#: "on" (corrected and mildly drifting logs kept as they are, strongly drifting
#: proxies' same-place recall up, segments flat); held out, raw Intel's same-place
#: scores rose but its segment scores fell, so it stays off by default
#: (docs/results/real-logs.md, session 9).
SCAN_MATCH_DEFAULT = "off"
#: Loop closure after scan matching (perception.loopclose; MatchConfig.loop_close).
#: Off: held out, raw Intel's star agreement fell and its replay took 770 s
#: (docs/results/real-logs.md, "loop closure after scan matching").
LOOP_CLOSE_DEFAULT = "off"


def _inputs(args: argparse.Namespace):
    """The log's records and the truth (None without --truth); exit code 2 on bad input."""
    if args.loop_close == "on" and args.scan_match != "on":
        print(f"input error: {args.log}: --loop-close on closes the loops of scan-matched poses: "
              f"it needs --scan-match on", file=sys.stderr)
        return None, None, 2
    read = read_log_or_report(args)
    if read is None:
        return None, None, 2
    records, what = read
    print(f"{what}; segmenting into visits and travels ...", flush=True)
    truth = None
    if args.truth:
        try:
            truth = load_truth(args.truth)
        except TruthFormatError as exc:
            print(f"input error: {exc}", file=sys.stderr)
            return None, None, 2
        if args.scan_match == "on":
            truth = truth_for_matched(truth, args.log)
    return records, truth, 0


def _say_notes(notes: list[str], folder: str) -> None:
    """Perception's repairs and drops: all in DIR/perception-notes.txt, the first few printed."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "perception-notes.txt"), "w", encoding="utf-8") as handle:
        handle.write("".join(n + "\n" for n in notes))
    for note in notes[:MAX_NOTES_SHOWN]:
        print("perception: " + note)
    if len(notes) > MAX_NOTES_SHOWN:
        print(f"perception: ... {len(notes) - MAX_NOTES_SHOWN} more in {folder}/perception-notes.txt")


def run_replay(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    records, truth, code = _inputs(args)
    if code:
        return code
    out = console(None, "visits")
    try:
        with StopRequest() as stop:
            rep = replay_records(records, cap=args.count_cap, out=out, stop=stop.reason,
                                 progress=lambda line: print(line, file=out, flush=True),
                                 misperception=args.misperception == "on",
                                 position=args.position == "on", config=DETECTORS[args.detector],
                                 settle=None if args.settle is None else args.settle == "on",
                                 joint_stars=args.joint_stars == "on")
    except PerceptionError as exc:
        finish(out)
        print(f"perception produced facts that break SPEC section 1:\n{exc}", file=sys.stderr)
        return 2
    finish(out)
    _say_notes(rep.notes, args.out)
    if rep.run.result is None or rep.run.result.map is None:
        print("no place neighbourhood found in the log: no map", file=sys.stderr)
        return EXIT_INTERRUPTED if rep.run.interrupted else 1
    scored = None
    if truth is not None:
        try:
            scored = score_replay(truth, rep.seg, records, args.log, rep.run.result.map)
        except (OSError, ValueError) as exc:
            print(f"input error: {args.truth}: cannot score {args.log} against it ({exc})", file=sys.stderr)
            return 2
    with StopRequest("finishing the output folder first"):
        data = _write(args, records, rep, truth, scored)
    for line in misperceived_lines(rep.run.result.map):   # one line per item (SPEC section 7)
        print(line.strip())
    splits = len(rep.run.obs.visits()) - 1 - len(rep.run.obs.travels)
    print(f"{splits} trace splits; online step median {statistics.median(rep.step_s or [0]):.2f} s, "
          f"max {max(rep.step_s or [0]):.2f} s")
    if len(rep.obs.travels) != len(rep.run.obs.travels):
        print(f"travels: {len(rep.obs.travels)} read off the log, "
              f"{len(rep.obs.travels) - len(rep.run.obs.travels)} dropped where the trace was split, "
              f"{len(rep.run.obs.travels)} in facts.lp and map.json")
    if scored:
        print(score_line(scored))
    print(f"{summary_line(data)} ({time.perf_counter() - start:.1f} s)")
    print(f"wrote {args.out}/: facts.lp map.json map.png counts.png run.png lpm_*.png perception-notes.txt "
          f"map.tmap2.yaml map.graphml index.html (open index.html in a browser)")
    return EXIT_INTERRUPTED if rep.run.interrupted else 0


def _write(args: argparse.Namespace, records, rep, truth, scored) -> dict:
    """Every output of the replay, staged and then renamed into ``args.out``."""
    with OutputFolder(args.out) as folder:
        data = write_outputs(rep.run, folder.staging, truth=scored.counts if scored else None,
                             interrupted=rep.run.interrupted,
                             constants=replay_consts(args.misperception == "on", args.position == "on"),
                             title=f"{os.path.basename(os.path.normpath(args.log))}: preferred map, relaxed layout",
                             visit_poses=visit_poses(rep.seg, records),
                             place_of_visit=scored.place_of_visit if scored else None,
                             centres={v: visit.core_xy for v, visit in enumerate(rep.seg.visits)},
                             pictures=lambda layout, into: _pictures(records, rep, truth, scored, into))
    return data


def _pictures(records, rep, truth, scored, folder: str) -> PageExtras:
    """run.png and lpm_*.png into ``folder``; the log's occupancy and path for
    the viewer to draw under the map."""
    draw_run(records, rep, folder, truth, scored)
    draw_replay_lpms(records, rep.seg, rep.run.result.map, folder, rep.config)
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
                    "map.graphml, index.html (the map viewer: open it in a browser), perception-notes.txt.\n"
                    "With --truth FILE (docs/log-truth.md) the map is scored against the log's truth.",
        epilog="example:\n  ssh-abducer replay ../shared/data/logs/intel-corrected.log.gz --out out/intel\n"
               "  ssh-abducer replay run.bag --scan-topic /front/scan --odom-topic /odom --out out/run")
    add_log_arguments(p)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--truth", metavar="FILE", help="topological truth of the log (docs/log-truth.md)")
    p.add_argument("--count-cap", type=int, default=100_000)
    p.add_argument("--detector", choices=sorted(DETECTORS), default="lpm",
                   help="perception's place detector: lpm (the default) or passes (pass by pass, "
                        "perception.passes)")
    p.add_argument("--misperception", choices=["on", "off"], default="on",
                   help="explain a visit no map explains by the fewest perception errors "
                        "(asp/misperception.lp) before splitting the trace (default on)")
    p.add_argument("--position", choices=["on", "off"], default="on",
                   help="the visits' positions as facts, used by the abducer (asp/position.lp: far-apart "
                        "visits are two places, a new place where an earlier visit stood costs, more when "
                        "their scans coincide (P4); default on)")
    p.add_argument("--settle", choices=["on", "off"], default=None,
                   help="the online abducer holds the choices of visits older than a window that stayed "
                        "the same for a few steps, released when no map explains a visit under them "
                        "(bridge.abduce.settle; default: bridge.replay.replay.SETTLE)")
    p.add_argument("--joint-stars", choices=["on", "off"], default="on" if JOINT_STARS else "off",
                   help="visits whose scans coincide get one star read from all their scans "
                        f"(perception.jointstar; default {'on' if JOINT_STARS else 'off'})")
    p.add_argument("--scan-match", choices=["on", "off"], default=SCAN_MATCH_DEFAULT,
                   help="correct the log's poses first by matching each scan against the latest ones "
                        f"(perception.scanmatch; for drifting wheel odometry; default {SCAN_MATCH_DEFAULT})")
    p.add_argument("--loop-close", choices=["on", "off"], default=LOOP_CLOSE_DEFAULT,
                   help="with --scan-match on: close the loops of the matched poses (revisits matched "
                        "against the earlier scans there, the pose graph relaxed; perception.loopclose; "
                        f"default {LOOP_CLOSE_DEFAULT})")
    p.set_defaults(run=run_replay)
