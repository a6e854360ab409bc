"""Misperception on and off (asp/misperception.lp): same maps, and what it costs.

For every fact file given (default: the LPM examples of ``asp/examples``;
the grid offices come from ``benchmarks/bench_abducer.py --write-facts DIR``
and explorations from ``python -m bridge explore ... --out DIR``), abduces
online visit by visit twice, with ``misperception=0`` and ``=1``, and prints
per file: visits, the preferred map of each (places, paths, segments, the
place and rotation of every visit), whether the two are the same map,
whether each is unique, the number of misperceived items (and of them
travels that passed a place unseen, kind M7), trace splits the online
driver made, and the median / max time of an online step, wall clock and
this process's CPU (the machine is shared: CPU time is what the step costs).
A benchmark, not a test: it asserts nothing.

Usage (from the repository root)::

    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py FACTS.lp ...
    PYTHONPATH=. .venv/bin/python benchmarks/bench_abducer.py --write-facts out/offices --sizes 5 8
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py out/offices/*.lp
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py --write-log-facts out/logfacts
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py out/logfacts/*.lp
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py --why out/logfacts/*.lp
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py -c appearance=2 out/team/facts.lp

``--why FACTS.lp ...`` explains the splits M1-M6 alone leave (every travel
closed to M7, as before M7 existed): for each, the visits up to it solved
again with one axiom off at a time (A2, A3, A5, A6, A7) and with one of the
last 8 travels dropped at a time; it prints those that make a map possible,
and whether a turn-back (a visit arrived at facing a deadend dstate and left
along its reverse) lies among the 4 visits before the split.

``--write-log-facts DIR`` writes the facts replay's perception makes of every
shared log (``../shared/data/logs``, as ``bench_replay.py``) to DIR/<log>.lp
and stops: the abducer alone is then measured on them.
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

import clingo

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.online import add_visit_online
from bridge.abduce.topomap import Result
from bridge.facts.schema import Observations, Travel, parse_file
from bridge.replay.replay import segmentation_facts
from perception.carmen import read_laser
from perception.segment import segment_run

ROOT = Path(__file__).resolve().parent.parent


LOGS_DIR = ROOT.parent / "shared" / "data" / "logs"
LOGS = ("intel-corrected.log.gz", "freiburg-079-corrected.log.gz", "csail-corrected.log.gz",
        "intel-raw-odometry.clf.gz")


def online(obs: Observations, misperception: int,
           consts: dict[str, int] | None = None) -> tuple[object, list[float], list[float], int]:
    """The last result, the wall and CPU time of every step (s) and the number of splits."""
    abducer = IncrementalAbducer({**(consts or {}), "misperception": misperception})
    times, cpu, splits, result = [], [], 0, None
    for v in obs.visits():
        start, start_cpu = time.perf_counter(), time.process_time()
        result, _, split = add_visit_online(abducer, obs.for_visit(v), count=False, cap=1, out=None)
        times.append(time.perf_counter() - start)
        cpu.append(time.process_time() - start_cpu)
        splits += split
    return result, times, cpu, splits


def write_log_facts(folder: str) -> None:
    """DIR/<log>.lp: the facts replay's perception makes of each shared log."""
    Path(folder).mkdir(parents=True, exist_ok=True)
    for log in LOGS:
        obs, _ = segmentation_facts(segment_run(read_laser(LOGS_DIR / log)))
        out = Path(folder) / (log.split(".")[0] + ".lp")
        out.write_text(obs.to_text())
        print(f"{out}: {len(obs.visits())} visits, {len(obs.travels)} travels", flush=True)


def _closed_online(obs: Observations, consts: dict[str, int]) -> tuple[IncrementalAbducer, Result]:
    """The visits of ``obs`` on one abducer with every travel closed to M7
    (misperception.lp's external ``mp_closed``): M1-M6 alone."""
    abducer = IncrementalAbducer(consts)
    for v in obs.visits():
        abducer.add_visit(obs.for_visit(v), solve=False)
        abducer.assign(clingo.Function("mp_closed", [clingo.Number(v)]), True)
    return abducer, abducer.preferred()


def _upto(obs: Observations, visit: int, cuts: set[int], drop: Travel | None = None) -> Observations:
    """The facts of visits up to ``visit``, without the travels into ``cuts`` nor ``drop``."""
    out = Observations()
    for v in obs.visits():
        if v <= visit:
            out.extend(obs.for_visit(v))
    out.travels = [t for t in out.travels if t.to_visit not in cuts and t != drop]
    sources = {t.visit for t in out.travels}
    out.lengths = [x for x in out.lengths if x.visit in sources]
    return out


def _turn_backs(obs: Observations, visits: range) -> list[int]:
    """Visits arrived at facing a deadend dstate and left along its reverse."""
    law = {(d.visit, d.index): d.law for d in obs.dstates}
    rev = {(r.visit, r.first): r.second for r in obs.reverses}
    into = {t.to_visit: t for t in obs.travels}
    out_of = {t.visit: t for t in obs.travels}
    return [v for v in visits if v in into and v in out_of and law[(v, into[v].arrival)] == "deadend"
            and out_of[v].dstate == rev[(v, into[v].arrival)]]


def why(name: str, obs: Observations) -> None:
    """Print, for each split M1-M6 alone leave, what removing makes a map possible."""
    consts, cuts = {"misperception": 1}, set()
    for v in obs.visits():
        if _closed_online(_upto(obs, v, cuts), consts)[1].map is not None:
            continue
        upto = _upto(obs, v, cuts)
        axioms = [a for a in ("a2", "a3", "a5", "a6", "a7")
                  if _closed_online(upto, {**consts, a: 0})[1].map is not None]
        travels = [f"{t.visit}->{t.to_visit}" for t in upto.travels if t.to_visit > v - 8
                   and _closed_online(_upto(obs, v, cuts, t), consts)[1].map is not None]
        print(f"{name}: split at visit {v}: a map with {', '.join(axioms) or 'no axiom'} off, "
              f"or without travel {', '.join(travels) or 'none'}; turn-backs "
              f"{_turn_backs(obs, range(v - 4, v + 1)) or 'none'}", flush=True)
        cuts.add(v)


def row(name: str, obs: Observations, consts: dict[str, int] | None = None) -> str:
    off, t_off, _, s_off = online(obs, 0, consts)
    on, t_on, c_on, s_on = online(obs, 1, consts)
    def size(r) -> str:
        m = r.map
        return "none" if m is None else f"{m.num_places}/{m.num_paths}/{m.num_segments}"
    same = "no"
    if off.map is not None and on.map is not None:
        if off.map.key() == on.map.key():
            same = "yes"
        elif not off.unique and on.cost[1:] == off.cost and not on.map.misperceived:
            same = "another of the optimal maps"   # the preferred map is not unique
    items = () if on.map is None else on.map.misperceived
    passed = sum(1 for m in items if m.kind == "passed")
    return (f"| {name} | {len(obs.visits())} | {size(off)} | {size(on)} | {same} "
            f"| {'yes' if off.unique else 'no'} / {'yes' if on.unique else 'no'} | {len(items)} ({passed}) "
            f"| {s_off} / {s_on} | {statistics.median(t_off):.3f} / {max(t_off):.3f} "
            f"| {statistics.median(t_on):.3f} / {max(t_on):.3f} "
            f"| {statistics.median(c_on):.3f} / {max(c_on):.3f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("facts", nargs="*", help="fact files (default: examples and offices)")
    parser.add_argument("--write-log-facts", metavar="DIR",
                        help="write the shared logs' replay facts to DIR and stop")
    parser.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V",
                        help="another constant for both runs (e.g. appearance=2 for a soft team)")
    parser.add_argument("--why", action="store_true",
                        help="for each split M1-M6 alone leave: what removing allows a map")
    args = parser.parse_args()
    consts = {k: int(v) for k, v in (c.split("=", 1) for c in args.const)}
    if args.write_log_facts:
        write_log_facts(args.write_log_facts)
        return
    if args.why:
        for f in args.facts:
            why(Path(f).stem, parse_file(f))
        return
    inputs: list[tuple[str, Observations]] = []
    if args.facts:
        inputs = [(str(Path(f).relative_to(Path(f).parent.parent)), parse_file(f)) for f in args.facts]
    else:
        for f in sorted((ROOT / "asp" / "examples").glob("*.lp")):
            if not f.stem.startswith("views"):
                inputs.append((f.stem, parse_file(str(f))))
    print("| facts | visits | off: places/paths/segments | on | same map | unique off / on "
          "| misperceived (passed) on | splits off / on | step s off (median / max) | on (median / max) "
          "| on, CPU s (median / max) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for name, obs in inputs:
        print(row(name, obs, consts), flush=True)


if __name__ == "__main__":
    main()
