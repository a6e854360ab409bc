"""Misperception on and off (asp/misperception.lp): same maps, and what it costs.

For every fact file given (default: the LPM examples of ``asp/examples``;
the grid offices come from ``benchmarks/bench_abducer.py --write-facts DIR``
and explorations from ``python -m bridge explore ... --out DIR``), abduces
online visit by visit twice, with ``misperception=0`` and ``=1``, and prints
per file: visits, the preferred map of each (places, paths, segments, the
place and rotation of every visit), whether the two are the same map,
whether each is unique, the number of misperceived items, trace splits the
online driver made, and the median / max time of an online step.
A benchmark, not a test: it asserts nothing.

Usage (from the repository root)::

    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py FACTS.lp ...
    PYTHONPATH=. .venv/bin/python benchmarks/bench_abducer.py --write-facts out/offices --sizes 5 8
    PYTHONPATH=. .venv/bin/python benchmarks/bench_misperception.py out/offices/*.lp
"""
from __future__ import annotations

import argparse
import statistics
import time
from pathlib import Path

from bridge.abduce.abducer import IncrementalAbducer
from bridge.abduce.online import add_visit_online
from bridge.facts.schema import Observations, parse_file

ROOT = Path(__file__).resolve().parent.parent


def online(obs: Observations, misperception: int) -> tuple[object, list[float], int]:
    """The last result, the time of every step (s) and the number of splits."""
    abducer = IncrementalAbducer({"misperception": misperception})
    times, splits, result = [], 0, None
    for v in obs.visits():
        start = time.perf_counter()
        result, _, split = add_visit_online(abducer, obs.for_visit(v), count=False, cap=1, out=None)
        times.append(time.perf_counter() - start)
        splits += split
    return result, times, splits


def row(name: str, obs: Observations) -> str:
    off, t_off, s_off = online(obs, 0)
    on, t_on, s_on = online(obs, 1)
    def size(r) -> str:
        m = r.map
        return "none" if m is None else f"{m.num_places}/{m.num_paths}/{m.num_segments}"
    same = "no"
    if off.map is not None and on.map is not None:
        if off.map.key() == on.map.key():
            same = "yes"
        elif not off.unique and on.cost[1:] == off.cost and not on.map.misperceived:
            same = "another of the optimal maps"   # the preferred map is not unique
    wrong = 0 if on.map is None else len(on.map.misperceived)
    return (f"| {name} | {len(obs.visits())} | {size(off)} | {size(on)} | {same} "
            f"| {'yes' if off.unique else 'no'} / {'yes' if on.unique else 'no'} | {wrong} "
            f"| {s_off} / {s_on} | {statistics.median(t_off):.3f} / {max(t_off):.3f} "
            f"| {statistics.median(t_on):.3f} / {max(t_on):.3f} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("facts", nargs="*", help="fact files (default: examples and offices)")
    args = parser.parse_args()
    inputs: list[tuple[str, Observations]] = []
    if args.facts:
        inputs = [(str(Path(f).relative_to(Path(f).parent.parent)), parse_file(f)) for f in args.facts]
    else:
        for f in sorted((ROOT / "asp" / "examples").glob("*.lp")):
            if not f.stem.startswith("views"):
                inputs.append((f.stem, parse_file(str(f))))
    print("| facts | visits | off: places/paths/segments | on | same map | unique off / on "
          "| misperceived (on) | splits off / on | step s off (median / max) | on (median / max) |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, obs in inputs:
        print(row(name, obs), flush=True)


if __name__ == "__main__":
    main()
