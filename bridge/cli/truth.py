"""``ssh-abducer truth LOG_OR_BAG --out DIR [--truth FILE]``: draw a log's
topological truth by hand, then check it, so that replays of one's own
robot's log can be scored (``replay --truth FILE``; rule and format in
docs/log-truth.md).

Without ``--truth``: DIR/log.png (the log's scans as one map, the route and
a metre grid, to read place centres off) and DIR/truth.template.json to fill
in. With ``--truth FILE``: the file is checked (exit 2 naming what is wrong),
DIR/truth.png draws it over the log, and one line per finding says what the
route covers and where it goes between places no segment joins.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from bridge.cli.common import EXIT_INPUT, add_log_arguments, read_input_or_report, read_log_or_report
from bridge.replay.inputs import ReplayInput
from bridge.replay.truthfile import draw_log, draw_truth, truth_report, truth_template
from bridge.report.outputs import OutputFolder, out_folder_problem
from perception.logtruth import LogTruth, TruthFormatError, load_truth
from perception.runmap import build_run_map

TEMPLATE = "truth.template.json"


def _truth_or_report(path: str) -> LogTruth | None:
    try:
        return load_truth(path)
    except TruthFormatError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return None


def _reference_records(args: argparse.Namespace, truth: LogTruth) -> tuple[list, str] | None:
    """The records whose frame the truth's places are in: the log's own, or,
    for a truth of a drifting log (``same_building_as``), its corrected log
    beside it."""
    if truth.reference_log is None:
        return read_log_or_report(args)
    reference = Path(args.log).parent / truth.reference_log
    print(f"{args.truth}: the places are in the frame of {truth.reference_log}; checking against {reference}")
    return read_input_or_report(ReplayInput(str(reference)))


def run_truth(args: argparse.Namespace) -> int:
    problem = out_folder_problem(args.out)
    if problem:
        print(f"input error: {problem}", file=sys.stderr)
        return EXIT_INPUT
    truth = _truth_or_report(args.truth) if args.truth else None
    if args.truth and truth is None:
        return EXIT_INPUT
    read = _reference_records(args, truth) if truth is not None else read_log_or_report(args)
    if read is None:
        return EXIT_INPUT
    records, what = read
    print(what)
    written = ["log.png", TEMPLATE if truth is None else "truth.png"]
    grid = build_run_map(records)
    with OutputFolder(args.out) as folder:
        draw_log(grid, records, os.path.join(folder.staging, "log.png"),
                 f"{os.path.basename(args.log)}: {len(records)} scans, the route (blue), a 1 m grid")
        if truth is None:
            with open(os.path.join(folder.staging, TEMPLATE), "w", encoding="utf-8") as handle:
                json.dump(truth_template(args.log), handle, indent=1)
                handle.write("\n")
        else:
            draw_truth(grid, records, truth, os.path.join(folder.staging, "truth.png"))
            for line in truth_report(truth, [r.pose[:2] for r in records]):
                print(line)
    print(f"wrote {args.out}/: " + " ".join(written))
    if truth is None:
        print(f"next: put place centres (x, y in metres off log.png) and segments into "
              f"{os.path.join(args.out, TEMPLATE)} (docs/log-truth.md), then run this again with --truth")
    return 0


def register(sub) -> None:
    p = sub.add_parser(
        "truth", help="draw and check a log's topological truth (to score replays against)",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Help draw a log's topological ground truth by hand, and check it.\n\n"
                    "Reads: a CARMEN log or ROS bag (as replay does); with --truth, a truth file\n"
                    "(docs/log-truth.md: place centres in the log's frame, segments between them).\n"
                    "Writes into --out: log.png (the log's map, route and a 1 m grid) and, without\n"
                    "--truth, truth.template.json to fill in; with --truth, truth.png (the truth over\n"
                    "the log) and a line per finding: the places and segments the route covers, places\n"
                    "it never enters, and steps between places that no segment joins.",
        epilog="example:\n  ssh-abducer truth ../shared/data/logs/intel-corrected.log.gz --out out/t\n"
               "  ssh-abducer truth ../shared/data/logs/intel-corrected.log.gz --out out/t "
               "--truth tests/data/truth/intel-corrected.truth.json")
    add_log_arguments(p)
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--truth", metavar="FILE", help="a filled-in truth file to check and draw")
    p.set_defaults(run=run_truth)
