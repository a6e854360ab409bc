"""Where each online step of a replay's facts spends its time (issue 11, session 9).

Feeds a fact file (e.g. replay's facts.lp, or ``out/crossed/*.lp`` from
``benchmarks/profile_replay_steps.py --write LOG``) visit by visit through
the online driver replay uses (:func:`bridge.abduce.online.add_visit_online`
with replay's constants), and prints one line per step: the step's wall time
split into grounding, the preferred-map solves (how many, and the slowest),
and counting; the misperceived items of the preferred map after the step
(of them passed, M7) and its cost. ``--from V`` prints only steps >= V;
``--stop-after S`` ends the run at the first step slower than S seconds.
A benchmark, not a test: it asserts nothing.

    PYTHONPATH=. .venv/bin/python benchmarks/profile_replay_steps.py FACTS.lp [-c NAME=V ...]
    PYTHONPATH=. .venv/bin/python benchmarks/profile_replay_steps.py --write intel-corrected.log.gz --crossed on
    PYTHONPATH=. .venv/bin/python benchmarks/profile_replay_steps.py --write intel-corrected.log.gz --drift 0 \
        --drift-kind strong --scan-match on --match loop_close=on
"""
from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from benchmarks.bench_replay import match_settings, read_matched  # noqa: E402
from bridge.abduce import abducer as abducer_mod  # noqa: E402
from bridge.abduce import online  # noqa: E402
from bridge.abduce.abducer import IncrementalAbducer  # noqa: E402
from bridge.abduce.settle import Settle  # noqa: E402
from bridge.facts.schema import parse_file  # noqa: E402
from bridge.replay.replay import replay_consts, segmentation_facts  # noqa: E402
from perception.crossed import CrossedConfig  # noqa: E402
from perception.segconfig import SegmentConfig  # noqa: E402
from perception.segment import segment_run  # noqa: E402

HELD_OUT = ("csail-corrected.log.gz", "intel-raw-odometry.clf.gz")


class Timer:
    """Accumulates wall time per phase for the current step."""

    def __init__(self) -> None:
        self.phase: Counter = Counter()
        self.solves: list[float] = []

    def wrap(self, name: str, fn):
        def timed(*args, **kwargs):
            start = time.perf_counter()
            try:
                return fn(*args, **kwargs)
            finally:
                spent = time.perf_counter() - start
                self.phase[name] += spent
                if name == "solve":
                    self.solves.append(spent)
        return timed


def install(timer: Timer) -> None:
    """Time the abducer's ground calls, preferred-map solves and counts."""
    abducer_mod.solve_preferred = timer.wrap("solve", abducer_mod.solve_preferred)
    abducer_mod._tied_above = timer.wrap("unique", abducer_mod._tied_above)  # noqa: SLF001
    IncrementalAbducer._ground = timer.wrap("ground", IncrementalAbducer._ground)  # noqa: SLF001
    IncrementalAbducer.count = timer.wrap("count", IncrementalAbducer.count)


def write_facts(log: str, crossed: bool, folder: Path, drift: int | None = None, kind: str = "default",
                match: list[str] | None = None) -> Path:
    """The facts replay makes of a develop log (``drift``: drifted, as bench_replay's;
    ``match``: scan-matched with these MatchConfig settings, [] for the defaults)."""
    if log in HELD_OUT:
        print(f"profile_replay_steps: {log} is held out", file=sys.stderr)
        raise SystemExit(2)
    records, _, _ = read_matched(log, drift, kind, None if match is None else match_settings(match))
    config = SegmentConfig(crossed=CrossedConfig() if crossed else None)
    obs, _ = segmentation_facts(segment_run(records, config), records)
    folder.mkdir(parents=True, exist_ok=True)
    tag = ("" if drift is None else f"-{kind}-drift{drift}") + ("" if match is None else "-matched" + "".join(
        f"-{m}" for m in match))
    out = folder / f"{log.split('.')[0]}{tag}-crossed-{'on' if crossed else 'off'}.lp"
    out.write_text(obs.to_text())
    print(f"{out}: {len(obs.visits())} visits, {len(obs.travels)} travels")
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("facts", nargs="?")
    ap.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V")
    ap.add_argument("--from", dest="start", type=int, default=0)
    ap.add_argument("--stop-after", type=float, default=None)
    ap.add_argument("--count", action="store_true", help="count candidates as replay does (cap 1000)")
    ap.add_argument("--settle", metavar="W,K[,STRATEGY]",
                    help="settle the past: window W visits, stable K steps (opt-strategy, default bb)")
    ap.add_argument("--write", metavar="LOG", help="write the facts of a develop log and stop")
    ap.add_argument("--crossed", choices=["on", "off"], default="off")
    ap.add_argument("--out", default="out/profile", help="folder for --write")
    ap.add_argument("--clingo", action="append", default=[], metavar="OPTION",
                    help="a clingo option for the abducer's Control, e.g. --clingo=--opt-strategy=usc")
    ap.add_argument("--drift", type=int, metavar="SEED", help="with --write: drift the log (bench_replay's)")
    ap.add_argument("--drift-kind", default="default", help="with --drift: default or strong")
    ap.add_argument("--scan-match", choices=["on", "off"], default="off", help="with --write: scan-match first")
    ap.add_argument("--match", action="append", default=[], metavar="NAME=V", help="a MatchConfig setting")
    args = ap.parse_args(argv)
    if args.write:
        write_facts(args.write, args.crossed == "on", Path(args.out), args.drift, args.drift_kind,
                    args.match if args.scan_match == "on" else None)
        return 0
    consts = {**replay_consts(True, True), **{k: int(v) for k, v in (c.split("=", 1) for c in args.const)}}
    obs = parse_file(args.facts)
    timer = Timer()
    install(timer)
    if args.clingo:
        make = abducer_mod.make_control
        abducer_mod.make_control = lambda c, extra=(), **kw: make(c, [*extra, *args.clingo], **kw)
    abd = IncrementalAbducer(consts)
    settle = (Settle(*[int(x) if x.isdigit() else x for x in args.settle.split(",")])
              if args.settle else None)
    total, slow = [], 0
    for v in obs.visits():
        timer.phase.clear()
        timer.solves.clear()
        start = time.perf_counter()
        result, _, _ = online.add_visit_online(abd, obs.for_visit(v), count=args.count, cap=1000, out=None,
                                                  settle=settle)
        spent = time.perf_counter() - start
        total.append(spent)
        items = result.map.misperceived if result.map else ()
        kinds = Counter(m.kind for m in items)
        if v >= args.start:
            print(f"step {v:3d}: {spent:6.2f} s  ground {timer.phase['ground']:5.2f}  solves "
                  f"{len(timer.solves)} = {timer.phase['solve']:6.2f} (max {max(timer.solves, default=0):5.2f}, of it unique {timer.phase['unique']:5.2f})  "
                  f"count {timer.phase['count']:5.2f}  | places {result.map.num_places if result.map else '-'} "
                  f"items {len(items)} {dict(kinds)} cost {list(result.cost)}"
                  + (f" settled {settle.upto}" if settle else ""), flush=True)
        if args.stop_after is not None and spent > args.stop_after:
            slow += 1
            if slow >= 2:
                print(f"stopped: two steps slower than {args.stop_after} s")
                break
    if settle:
        print(f"released at steps {settle.releases}")
    total.sort()
    print(f"steps {len(total)}: median {total[len(total) // 2]:.2f} s, max {total[-1]:.2f} s, sum {sum(total):.1f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
