"""Speed of the map abducer on grid offices (issue 2, "Speed").

For the 5x5, 8x8 and 10x10 benchmark offices of :mod:`bridge.synthetic.gridoffice`
(fixed seeds, about 55, 150 and 230 visits), prints the number of visits,
whether the preferred map is the true one (places, paths, segments and the
place of every visit against the ground truth), the single-shot time to a
proven preferred map, and the incremental time per step (median, max).

Targets from issue 2: 8x8 proven in under 5 s, 10x10 under 30 s, median
incremental step under 0.5 s. This is a benchmark, not a test: it asserts
nothing and prints what it measures.

Usage (from the repository root)::

    .venv/bin/python benchmarks/bench_abducer.py                 # all sizes
    .venv/bin/python benchmarks/bench_abducer.py --sizes 5 8     # some sizes
    .venv/bin/python benchmarks/bench_abducer.py --write-facts DIR  # only write DIR/officeNxN.lp
    .venv/bin/python benchmarks/bench_abducer.py --visits 20     # first 20 visits only

Each measurement runs in a child process, killed after ``--timeout`` seconds
(default 120) and capped at ``--memory-gb`` of address space (default 8).

It uses ``bridge.abduce.abducer`` (``solve``, ``IncrementalAbducer``). When that
module cannot be imported it falls back to a plain single-shot clingo solve of
``asp/ssh.lp`` and reports no incremental times.
"""
from __future__ import annotations

import argparse
import json
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bridge.abduce.abducer import solve  # noqa: E402
from bridge.facts.schema import Observations  # noqa: E402
from bridge.synthetic.graphrun import Run, simulate  # noqa: E402
from bridge.synthetic.graphworld import GraphWorld, Truth  # noqa: E402
from bridge.synthetic.gridoffice import office  # noqa: E402

#: Benchmark offices: grid size -> (office seed, fact-noise seed). Office seeds
#: are chosen so the visit counts land near the issue's 55, 150 and 230.
OFFICES: dict[int, tuple[int, int]] = {5: (2, 0), 8: (1, 0), 10: (0, 0)}


class MapSummary(NamedTuple):
    """What the benchmark compares against the truth."""

    num_places: int
    num_paths: int
    num_segments: int
    place_of: dict[int, int]
    unique: bool | None


class Bench(NamedTuple):
    """One benchmark office: its world, the run's facts and truth."""

    n: int
    world: GraphWorld
    run: Run
    truth: Truth


def benchmark(n: int, visits: int | None = None) -> Bench:
    """The n x n benchmark office, its frontier run (cut to its first ``visits``
    visits if given) and the ground truth of what the run observed."""
    office_seed, fact_seed = OFFICES[n]
    world, route = office(n, office_seed)
    run = simulate(world, [route[:visits] if visits else route], seed=fact_seed)
    return Bench(n, world, run, world.observed_truth(run.routes))


def write_facts(directory: Path, sizes: list[int], visits: int | None = None) -> None:
    """Write ``officeNxN.lp`` (``officeNxN-vK.lp`` when cut to K visits) for each size."""
    directory.mkdir(parents=True, exist_ok=True)
    for n in sizes:
        bench = benchmark(n, visits)
        path = directory / (f"office{n}x{n}.lp" if visits is None else f"office{n}x{n}-v{visits}.lp")
        t = bench.truth
        header = (f"% benchmark office {n}x{n} (office seed {OFFICES[n][0]}, fact seed {OFFICES[n][1]}): "
                  f"{len(bench.run.place_of)} visits; truth {t.num_places} places, "
                  f"{t.num_paths_with_segment} paths, {t.num_segments} segments\n")
        path.write_text(header + bench.run.obs.to_text(), encoding="utf-8")
        print(f"wrote {path}")


def correct(summary: MapSummary | None, bench: Bench) -> bool:
    """Whether a map is the true one: places, segments, the place of every visit,
    and paths (counted with or without untravelled fragments: they differ only
    on a route cut short, and the map object may count either way)."""
    if summary is None:
        return False
    t = bench.truth
    return (summary.num_places == t.num_places and summary.num_segments == t.num_segments
            and summary.num_paths in (t.num_paths, t.num_paths_with_segment)
            and dict(summary.place_of) == bench.run.true_place_names())


def _summary_of(result) -> MapSummary | None:
    """A ``bridge.abduce.topomap.Result`` as a :class:`MapSummary` (None when no map)."""
    m = result.map
    if m is None:
        return None
    return MapSummary(m.num_places, m.num_paths, m.num_segments, dict(m.place_of),
                      getattr(result, "unique", None))


def single_shot(obs: Observations) -> tuple[MapSummary | None, float]:
    """Preferred map of all facts and the wall time to prove it, seconds."""
    start = time.perf_counter()
    result = solve(obs)
    return _summary_of(result), time.perf_counter() - start


def incremental(obs: Observations, report=None) -> tuple[MapSummary | None, list[float]] | None:
    """Feed the visits one at a time; the final map and the time of every step.

    ``report(visit, seconds)`` is called after each step (the worker streams
    step times so a run cut off by the timeout still reports them). None when
    ``bridge.abduce.abducer`` is not available.
    """
    try:
        from bridge.abduce.abducer import IncrementalAbducer
    except ImportError:
        return None
    abducer = IncrementalAbducer()
    times: list[float] = []
    result = None
    for v in obs.visits():
        start = time.perf_counter()
        result = abducer.add_visit(obs.for_visit(v))
        times.append(time.perf_counter() - start)
        if report is not None:
            report(v, times[-1])
    return (_summary_of(result) if result is not None else None), times


# ------------------------------------------------------------------ workers
# Each measurement runs in a child process with a wall-clock timeout and a
# memory cap, so one office that grounds too much cannot stall the table.

def _worker(mode: str, n: int, visits: int | None) -> int:
    """Child process: measure one office, stream ``step`` lines, end with ``result``."""
    bench = benchmark(n, visits)
    if mode == "single":
        summary, seconds = single_shot(bench.run.obs)
        print("result", json.dumps({"seconds": seconds, "summary": _summary_json(summary),
                                    "correct": correct(summary, bench)}), flush=True)
        return 0
    out = incremental(bench.run.obs, report=lambda v, t: print("step", v, f"{t:.6f}", flush=True))
    if out is None:
        print("result", json.dumps({"missing": True}), flush=True)
        return 0
    summary, _ = out
    print("result", json.dumps({"summary": _summary_json(summary), "correct": correct(summary, bench)}),
          flush=True)
    return 0


def _summary_json(summary: MapSummary | None) -> dict | None:
    return None if summary is None else {"places": summary.num_places, "paths": summary.num_paths,
                                         "segments": summary.num_segments, "unique": summary.unique}


class Measured(NamedTuple):
    """What a worker reported: its result (None if it never finished), step times, status."""

    result: dict | None
    steps: list[float]
    status: str  # "ok", "timeout 120 s", "failed: ..."


def measure(mode: str, n: int, visits: int | None, timeout: float, memory_gb: float) -> Measured:
    """Run one worker; kill it after ``timeout`` seconds."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", mode, "--sizes", str(n)]
    if visits is not None:
        cmd += ["--visits", str(visits)]

    def limit() -> None:
        cap = int(memory_gb * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (cap, cap))

    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, cwd=ROOT, preexec_fn=limit)
        try:
            proc.wait(timeout=timeout)
            status = "ok" if proc.returncode == 0 else ""
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
            status = f"timeout {timeout:g} s"
        out.seek(0)
        err.seek(0)
        lines = out.read().splitlines()
        if not status:
            tail = [x for x in err.read().splitlines() if x.strip()][-1:] or [f"exit {proc.returncode}"]
            status = f"failed: {tail[0][:60]}"
    steps = [float(x.split()[2]) for x in lines if x.startswith("step ")]
    results = [json.loads(x[len("result "):]) for x in lines if x.startswith("result ")]
    return Measured(results[0] if results else None, steps, status)


def _counts(result: dict | None) -> str:
    summary = None if result is None else result.get("summary")
    return "-" if summary is None else f"{summary['places']}/{summary['paths']}/{summary['segments']}"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=sorted(OFFICES),
                        choices=sorted(OFFICES), help="grid sizes to run")
    parser.add_argument("--visits", type=int, default=None,
                        help="only the first VISITS visits of each route (for diagnosis)")
    parser.add_argument("--write-facts", type=Path, metavar="DIR",
                        help="only write the fact files officeNxN.lp into DIR")
    parser.add_argument("--no-incremental", action="store_true", help="skip the incremental runs")
    parser.add_argument("--timeout", type=float, default=120.0,
                        help="seconds allowed per measurement (default 120)")
    parser.add_argument("--memory-gb", type=float, default=8.0,
                        help="address-space cap per measurement, GiB (default 8)")
    parser.add_argument("--worker", choices=("single", "incremental"), help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.visits is not None and args.visits < 1:
        parser.error("--visits must be at least 1")
    if args.worker:
        return _worker(args.worker, args.sizes[0], args.visits)
    if args.write_facts is not None:
        write_facts(args.write_facts, args.sizes, args.visits)
        return 0
    print(f"{'office':<7} {'visits':>6} {'truth P/Pa/S':>13} {'map P/Pa/S':>13} {'true':>5} "
          f"{'unique':>6} {'single s':>9} {'incr med s':>10} {'incr max s':>10} {'steps':>5} {'incr true':>9}")
    for n in args.sizes:
        bench = benchmark(n, args.visits)
        t = bench.truth
        single = measure("single", n, args.visits, args.timeout, args.memory_gb)
        res = single.result
        seconds = f"{res['seconds']:.3f}" if res else single.status
        right = str(res["correct"]) if res else "-"
        unique = "?" if not res or not res["summary"] or res["summary"]["unique"] is None \
            else str(res["summary"]["unique"])
        med = mx = inc_ok = "n/a"
        done = "-"
        if not args.no_incremental:
            inc = measure("incremental", n, args.visits, args.timeout, args.memory_gb)
            if inc.steps:
                med, mx = f"{statistics.median(inc.steps):.3f}", f"{max(inc.steps):.3f}"
            done = str(len(inc.steps))
            if inc.result and not inc.result.get("missing"):
                inc_ok = str(inc.result["correct"])
            elif inc.result is None:
                inc_ok = inc.status
        print(f"{n}x{n:<5} {len(bench.run.place_of):>6} "
              f"{f'{t.num_places}/{t.num_paths_with_segment}/{t.num_segments}':>13} {_counts(res):>13} "
              f"{right:>5} {unique:>6} {seconds:>9} {med:>10} {mx:>10} {done:>5} {inc_ok:>9}", flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
