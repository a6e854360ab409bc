"""Replay one develop log with the online abducer's per-step lines, its CPU time, and a
cache for diag_segments.py / diag_ungrouped.py (issue 11, session 16; develop logs only).

    PYTHONPATH=. .venv/bin/python benchmarks/diag_steps.py LOG [--settle on|off] [--segment NAME=V ...]
        [--cache DIR]

Where a replay spends its time: every online step's line (bridge.abduce.online) as it
happens, then the process's CPU seconds after reading the log (perception and
abduction), each step's wall seconds and the scores (bridge.replay.truth.score_replay,
as bench_replay.py's). ``--settle on``: the online abducer settles the past with
bridge.abduce.settle.Settle's defaults (replay's default is off). ``--cache DIR``: the
replay is kept as diag_ungrouped.py's cache (the same DIR then serves diag_segments.py
and diag_ungrouped.py for this setting). Held-out logs are refused.
"""
from __future__ import annotations

import argparse
import os
import pickle
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_replay import LOGS_DIR, read_log, refuse_held_out, settings_of  # noqa: E402
from bridge.abduce.settle import Settle  # noqa: E402
from bridge.replay.replay import replay_records  # noqa: E402
from bridge.replay.truth import score_replay  # noqa: E402
from perception.segconfig import SegmentConfig  # noqa: E402


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--settle", choices=["on", "off"], default="off")
    ap.add_argument("--segment", action="append", default=[], metavar="NAME=V")
    ap.add_argument("--cache", metavar="DIR")
    args = ap.parse_args(argv)
    if refuse_held_out("diag_steps", [args.log]):
        return 2
    config = SegmentConfig()._replace(**settings_of(args.segment, SegmentConfig()))
    records, truth = read_log(args.log)
    start = time.process_time()
    rep = replay_records(records, cap=1000, config=config, settle=Settle() if args.settle == "on" else False,
                         out=sys.stdout, progress=lambda line: print(line, flush=True))
    print(f"cpu {time.process_time() - start:.1f} s (perception {rep.segment_s:.1f} s wall)")
    print("steps (wall s): " + " ".join(f"{s:.1f}" for s in rep.step_s))
    topo = rep.run.result.map
    s = score_replay(truth, rep.seg, records, str(LOGS_DIR / args.log), topo).score
    print(f"{len(rep.seg.visits)} visits, same P/R {s.same_precision:.2f}/{s.same_recall:.2f}, "
          f"seg P/R {s.segment_precision:.2f}/{s.segment_recall:.2f}")
    if args.cache:
        os.makedirs(args.cache, exist_ok=True)
        with open(os.path.join(args.cache, args.log.split(".")[0] + ".pickle"), "wb") as f:
            pickle.dump((rep.seg, rep.obs, dict(topo.place_of), [(x.place, x.to_place) for x in topo.undirected_segments()],
                         [m.atom() for m in (rep.run.result.misperceived or ())]), f)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
