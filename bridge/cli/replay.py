"""``python -m bridge replay LOG --out DIR``: replay a recorded laser log
through perception and the online abducer, with the outputs of ``explore``."""
from __future__ import annotations

import argparse
import os
import sys
import time

from bridge.abduce.online import abduce_online
from bridge.facts.errors import describe_errors
from bridge.facts.validate import validate
from bridge.replay.replay import draw_run, segmentation_facts
from bridge.report.outputs import write_outputs
from bridge.report.summary import summary_line
from perception.carmen import CarmenFormatError, read_laser
from perception.segment import segment_run


def run_replay(args: argparse.Namespace) -> int:
    start = time.perf_counter()
    try:
        records = read_laser(args.log)
    except (OSError, CarmenFormatError, ValueError) as exc:
        print(f"input error: {args.log}: {exc}", file=sys.stderr)
        return 2
    if not records:
        print(f"input error: {args.log}: no FLASER/ROBOTLASER1 lines", file=sys.stderr)
        return 2
    print(f"{args.log}: {len(records)} scans; segmenting into visits and travels ...", flush=True)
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
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], cap=args.count_cap)
    data = write_outputs(run, args.out, truth=None,
                         title=f"{os.path.basename(args.log)}: preferred map, relaxed layout")
    draw_run(records, seg, run, args.out)
    print(f"{summary_line(data)} ({time.perf_counter() - start:.1f} s)")
    print(f"wrote {args.out}/: facts.lp map.json map.png counts.png run.png")
    return 0


def register(sub) -> None:
    p = sub.add_parser("replay", help="the pipeline over a recorded CARMEN log")
    p.add_argument("log", help="CARMEN log (.log, .clf, optionally .gz)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--count-cap", type=int, default=100_000)
    p.set_defaults(run=run_replay)
