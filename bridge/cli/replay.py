"""``python -m bridge replay LOG --out DIR [--truth FILE]``: replay a recorded laser
log through perception and the online abducer, with the outputs of ``explore``;
with ``--truth``, score the map against the log's hand-drawn topological truth."""
from __future__ import annotations

import argparse
import os
import statistics
import sys
import time

from bridge.cli.interrupt import EXIT_INTERRUPTED, StopRequest
from bridge.replay.replay import PerceptionError, draw_run, misperceived_visits, replay_records
from bridge.replay.truth import score_line, score_replay, visit_poses
from bridge.report.outputs import OutputFolder, write_outputs
from bridge.report.summary import summary_line
from perception.carmen import CarmenFormatError, read_laser
from perception.logtruth import TruthFormatError, load_truth

MAX_NOTES_SHOWN = 12


def _inputs(args: argparse.Namespace):
    """The log's records and the truth (None without --truth); exit code 2 on bad input."""
    try:
        records = read_laser(args.log)
    except (OSError, CarmenFormatError, ValueError) as exc:
        text = str(exc)        # the reader's errors name the file already
        print(f"input error: {text if args.log in text else f'{args.log}: {text}'}", file=sys.stderr)
        return None, None, 2
    if not records:
        print(f"input error: {args.log}: no FLASER/ROBOTLASER1 lines", file=sys.stderr)
        return None, None, 2
    truth = None
    if args.truth:
        try:
            truth = load_truth(args.truth)
        except TruthFormatError as exc:
            print(f"input error: {exc}", file=sys.stderr)
            return None, None, 2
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
    print(f"{args.log}: {len(records)} scans; segmenting into visits and travels ...", flush=True)
    try:
        with StopRequest() as stop:
            rep = replay_records(records, cap=args.count_cap, out=sys.stdout, progress=print,
                                 stop=stop.reason)
    except PerceptionError as exc:
        print(f"perception produced facts that break SPEC section 1:\n{exc}", file=sys.stderr)
        return 2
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
    for v in sorted(misperceived_visits(rep.run.result)):
        print(f"misperceived: visit {v}")
    splits = len(rep.run.obs.visits()) - 1 - len(rep.run.obs.travels)
    print(f"{splits} trace splits; online step median {statistics.median(rep.step_s or [0]):.2f} s, "
          f"max {max(rep.step_s or [0]):.2f} s")
    if scored:
        print(score_line(scored))
    print(f"{summary_line(data)} ({time.perf_counter() - start:.1f} s)")
    print(f"wrote {args.out}/: facts.lp map.json map.png counts.png run.png perception-notes.txt")
    return EXIT_INTERRUPTED if rep.run.interrupted else 0


def _write(args: argparse.Namespace, records, rep, truth, scored) -> dict:
    """Every output of the replay, staged and then renamed into ``args.out``."""
    folder = OutputFolder(args.out)
    try:
        data = write_outputs(rep.run, folder.staging, truth=scored.counts if scored else None,
                             interrupted=rep.run.interrupted,
                             title=f"{os.path.basename(args.log)}: preferred map, relaxed layout",
                             visit_poses=visit_poses(rep.seg, records),
                             place_of_visit=scored.place_of_visit if scored else None)
        draw_run(records, rep, folder.staging, truth, scored)
    except BaseException:
        folder.discard()
        raise
    folder.commit()
    return data


def register(sub) -> None:
    p = sub.add_parser("replay", help="the pipeline over a recorded CARMEN log")
    p.add_argument("log", help="CARMEN log (.log, .clf, optionally .gz)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--truth", metavar="FILE", help="topological truth of the log (docs/log-truth.md)")
    p.add_argument("--count-cap", type=int, default=100_000)
    p.set_defaults(run=run_replay)
