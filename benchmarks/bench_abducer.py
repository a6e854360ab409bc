"""Speed and memory of the map abducer, both paths (issues 2 and 12).

Cases:

- ``officeN``: the N x N jittered grid office of
  :mod:`bridge.synthetic.gridoffice` explored by its frontier route, headings
  drifting 3 degrees per travel (sizes 5, 8, 10, 14, 20: about 55, 150,
  230, 440 and 870 visits);
- ``corridorM``: two dead ends joined by one corridor, driven back and forth
  M times (M + 1 visits, 2 places).

Paths, each in a child process (wall time, peak RSS of that child from
``os.wait4``, killed after ``--timeout`` seconds, address space capped at
``--memory-gb``; "cpu s" is the CPU time of the measured work alone, the
solve in the worker or the clingo child, which a loaded machine changes
less than the wall time):

- ``cli``: ``python -m clingo asp/ssh.lp FACTS.lp --stats`` to a proven
  optimum (ground = clingo's total time minus its solving time), with
  ``--cli-args`` appended (e.g. the fast command line of issue 12,
  ``-c display_paths=0 --opt-strategy=usc --opt-usc-shrink=min``);
- ``library``: :func:`bridge.abduce.abducer.solve`'s steps, ground and solve
  timed apart;
- ``online``: :class:`~bridge.abduce.abducer.IncrementalAbducer`, one visit
  per step (median and max step).

"true" says whether the preferred map groups the visits as the true places
(and has their numbers of places and segments). A benchmark, not a test: it
asserts nothing and prints what it measures::

    python benchmarks/bench_abducer.py                         # every case
    python benchmarks/bench_abducer.py --cases office8 corridor100 --paths cli library
    python benchmarks/bench_abducer.py --write-facts DIR       # only write DIR/CASE.lp
    python benchmarks/bench_abducer.py --aliased               # aliased-office explored, counts on/off
    python benchmarks/bench_abducer.py --cases office8 --office-seed 7   # a held-out office
    python benchmarks/bench_abducer.py --cases office14 --paths library --threads 2   # clasp portfolio
    python benchmarks/bench_abducer.py --cases office14 --paths online --search bb   # before session 11
    python benchmarks/bench_abducer.py --cases office8 --paths cli --cli-args='-c display_paths=0'
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import shlex
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bridge.abduce.abducer import IncrementalAbducer, solve_preferred  # noqa: E402
from bridge.abduce.search import SEARCH  # noqa: E402
from bridge.abduce.program import ASP_DIR, SHOW, load_program, make_control  # noqa: E402
from bridge.abduce.topomap import Decoder  # noqa: E402
from bridge.agents.explore import explore_world  # noqa: E402
from bridge.synthetic.graphrun import Run, simulate  # noqa: E402
from bridge.synthetic.graphworld import GraphWorld, Place, corridor  # noqa: E402
from bridge.synthetic.gridoffice import office  # noqa: E402
from sim.worlds import load as load_world  # noqa: E402

#: Office size -> (office seed, fact seed).
OFFICES: dict[int, tuple[int, int]] = {5: (2, 0), 8: (1, 0), 10: (0, 0), 14: (0, 0), 20: (0, 0)}
#: Corridor cases: travels back and forth.
CORRIDORS = (100, 200, 500, 1000)
CASES = [f"office{n}" for n in OFFICES] + [f"corridor{m}" for m in CORRIDORS]
PATHS = ("cli", "library", "online")
#: A simulated exploration whose counting the issue measured (21 identical junctions).
ALIASED = "aliased-office"
#: ``--search``: clasp's search on the library and online paths (one thread):
#: "default" the abducer's own (SEARCH), "bb" model-guided descent (clasp's
#: default, both paths before session 11), "usc" core-guided (SEARCH).
SEARCHES = {"bb": ("--opt-strategy=bb",), "usc": SEARCH}


class Case(NamedTuple):
    """One benchmark: its run (facts and the true place of every visit)."""

    name: str
    run: Run
    truth_places: int
    truth_segments: int


def corridor_world(length_m: float = 12.0) -> GraphWorld:
    """Two dead ends joined by one straight corridor."""
    places = (Place(0.0, 0.0), Place(length_m, 0.0))
    return GraphWorld(places, (corridor(places, 0, 1),), name="corridor")


def make_case(name: str, office_seed: int | None = None) -> Case:
    """The facts and truth of a case name (``office14``, ``corridor1000``);
    ``office_seed`` replaces the office's seed of :data:`OFFICES` (held-out
    offices, never looked at while the encoding was designed)."""
    if name.startswith("office"):
        n = int(name[len("office"):])
        office_seed, fact_seed = (OFFICES[n] if office_seed is None
                                  else (office_seed, OFFICES[n][1]))
        world, route = office(n, office_seed)
        run = simulate(world, [route], seed=fact_seed)
    else:
        travels = int(name[len("corridor"):])
        world = corridor_world()
        run = simulate(world, [[v % 2 for v in range(travels + 1)]], seed=0)
    truth = world.observed_truth(run.routes)
    return Case(name, run, truth.num_places, truth.num_segments)


def _is_true(place_of: dict[int, int], segments: int, case: Case) -> bool:
    return (place_of == case.run.true_place_names() and segments == case.truth_segments
            and len(set(place_of.values())) == case.truth_places)


# ------------------------------------------------------------------ workers

def _cpu(who: int = resource.RUSAGE_SELF) -> float:
    """CPU seconds (user + system) of this process or of its waited-for children."""
    usage = resource.getrusage(who)
    return usage.ru_utime + usage.ru_stime


def _work_library(case: Case, threads: int = 1, search: str = "default") -> dict:
    cpu = _cpu()
    start = time.perf_counter()
    ctl = make_control(None, SEARCHES.get(search, SEARCH) if threads == 1 else (), threads=threads)
    load_program(ctl, online=False, extra=SHOW)
    ctl.add("base", [], case.run.obs.to_text())
    ctl.ground([("base", [])])
    ground = time.perf_counter() - start
    decoder = Decoder()
    decoder.add(case.run.obs)
    result = solve_preferred(ctl, decoder)
    total = time.perf_counter() - start
    m = result.map
    return {"seconds": total, "ground": ground, "solve": total - ground, "cpu": _cpu() - cpu,
            "places": None if m is None else m.num_places, "unique": result.unique,
            "true": m is not None and _is_true(m.place_of, m.num_segments, case)}


def _work_online(case: Case, threads: int = 1, search: str = "default") -> dict:
    abducer = (IncrementalAbducer(threads=threads) if search == "default"
               else IncrementalAbducer(threads=threads, search=SEARCHES[search]))
    obs = case.run.obs
    result = None
    for v in obs.visits():
        start = time.perf_counter()
        result = abducer.add_visit(obs.for_visit(v))
        print("step", v, f"{time.perf_counter() - start:.6f}", flush=True)
    m = None if result is None else result.map
    return {"places": None if m is None else m.num_places,
            "true": m is not None and _is_true(m.place_of, m.num_segments, case)}


def _work_cli(case: Case, cli_args: str = "") -> dict:
    with tempfile.NamedTemporaryFile("w", suffix=".lp", delete=False) as handle:
        handle.write(case.run.obs.to_text())
    try:
        cpu = _cpu(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        done = subprocess.run([sys.executable, "-m", "clingo", str(ASP_DIR / "ssh.lp"), handle.name,
                               "--stats", "--warn=none", *shlex.split(cli_args)],
                              capture_output=True, text=True, cwd=ROOT)
        total = time.perf_counter() - start
        cpu = _cpu(resource.RUSAGE_CHILDREN) - cpu
    finally:
        os.unlink(handle.name)
    lines = done.stdout.splitlines()
    answers = [i for i, x in enumerate(lines) if x.startswith("Answer:")]
    atoms = lines[answers[-1] + 1].split() if answers else []
    place_of = {int(a[6:-1].split(",")[0]): int(a[6:-1].split(",")[1]) for a in atoms if a.startswith("place(")}
    segments = sum(1 for a in atoms if a.startswith("segment(")) // 2
    stats = next((x for x in lines if x.startswith("Time")), "")
    solving = float(stats.split("Solving:")[1].split("s")[0]) if "Solving:" in stats else 0.0
    return {"seconds": total, "ground": total - solving, "solve": solving, "cpu": cpu,
            "places": len(set(place_of.values())) if place_of else None,
            "optimum": "OPTIMUM FOUND" in done.stdout,
            "true": bool(place_of) and _is_true(place_of, segments, case)}


def _work_explore(world_name: str, count: bool) -> dict:
    start = time.perf_counter()
    run = explore_world(load_world(world_name), seed=0, count=count, out=None)
    counts = [c for c in run.counts if c is not None]
    return {"seconds": time.perf_counter() - start, "visits": len(run.obs.visits()),
            "final_count": counts[-1] if counts else None, "capped": any(run.capped)}


def _worker(path: str, name: str, office_seed: int | None, threads: int = 1,
            search: str = "default", cli_args: str = "") -> int:
    if path in ("explore", "explore-nocount"):
        print("result", json.dumps(_work_explore(name, path == "explore")), flush=True)
        return 0
    case = make_case(name, office_seed)
    if path in ("library", "online"):
        work = {"library": _work_library, "online": _work_online}[path]
        print("result", json.dumps(work(case, threads, search)), flush=True)
        return 0
    print("result", json.dumps(_work_cli(case, cli_args)), flush=True)
    return 0


# ------------------------------------------------------------------ parent

class Measured(NamedTuple):
    result: dict | None
    steps: list[float]
    seconds: float
    peak_mb: float
    status: str


def measure(path: str, name: str, timeout: float, memory_gb: float,
            office_seed: int | None = None, threads: int = 1, search: str = "default",
            cli_args: str = "") -> Measured:
    """Run one worker in a child; its wall time and peak RSS (the cli path's
    clingo runs in the worker's own child, which wait4 includes)."""
    cmd = [sys.executable, str(Path(__file__).resolve()), "--worker", path, "--cases", name]
    if office_seed is not None:
        cmd += ["--office-seed", str(office_seed)]
    if threads > 1:
        cmd += ["--threads", str(threads)]
    if search != "default":
        cmd += ["--search", search]
    if cli_args:
        cmd.append(f"--cli-args={cli_args}")

    def limit() -> None:
        cap = int(memory_gb * 2**30)
        resource.setrlimit(resource.RLIMIT_AS, (cap, cap))

    with tempfile.TemporaryFile("w+") as out, tempfile.TemporaryFile("w+") as err:
        start = time.perf_counter()
        proc = subprocess.Popen(cmd, stdout=out, stderr=err, cwd=ROOT, preexec_fn=limit,
                                start_new_session=True)
        timer = threading.Timer(timeout, lambda: os.killpg(proc.pid, 9))
        timer.start()
        _, status, usage = os.wait4(proc.pid, 0)
        timer.cancel()
        seconds = time.perf_counter() - start
        proc.returncode = os.waitstatus_to_exitcode(status)
        out.seek(0)
        lines = out.read().splitlines()
        err.seek(0)
        tail = [x for x in err.read().splitlines() if x.strip()][-1:]
    peak = usage.ru_maxrss / 1024  # wait4: the child and its waited-for children (clingo)
    steps = [float(x.split()[2]) for x in lines if x.startswith("step ")]
    results = [json.loads(x[len("result "):]) for x in lines if x.startswith("result ")]
    if results:
        state = "ok"
    elif seconds >= timeout:
        state = f"timeout {timeout:g} s"
    else:
        state = "failed: " + (tail[0][:50] if tail else f"exit {proc.returncode}")
    return Measured(results[0] if results else None, steps, seconds, peak, state)


def _row(name: str, path: str, m: Measured) -> str:
    r = m.result or {}
    def num(key: str) -> str:
        return f"{r[key]:.2f}" if isinstance(r.get(key), float) else "-"
    if path == "online":
        med = f"{statistics.median(m.steps):.3f}" if m.steps else "-"
        mx = f"{max(m.steps):.3f}" if m.steps else "-"
        body = f"{'-':>8} {'-':>8} {'-':>8} {med:>8} {mx:>8} {len(m.steps):>6} {'-':>7}"
    else:
        body = (f"{num('seconds'):>8} {num('ground'):>8} {num('solve'):>8} {'-':>8} {'-':>8} {'-':>6}"
                f" {num('cpu'):>7}")
    places = r.get("places", "-")
    true = str(r.get("true", "-")) if r else "-"
    return (f"{name:<13} {path:<8} {body} {m.peak_mb:>8.0f} {str(places):>6} {true:>5} "
            f"{m.status}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cases", nargs="+", default=CASES, choices=[*CASES, ALIASED])
    parser.add_argument("--paths", nargs="+", default=list(PATHS), choices=PATHS)
    parser.add_argument("--timeout", type=float, default=600.0, help="seconds per measurement")
    parser.add_argument("--memory-gb", type=float, default=8.0, help="address-space cap per child")
    parser.add_argument("--write-facts", type=Path, metavar="DIR", help="only write DIR/CASE.lp")
    parser.add_argument("--aliased", action="store_true",
                        help=f"only explore {ALIASED} in the simulator, with and without counts")
    parser.add_argument("--office-seed", type=int, metavar="S",
                        help="every office with seed S instead of its own (held-out offices)")
    parser.add_argument("--threads", type=int, default=1, metavar="N",
                        help="the library and online paths with N clasp threads (a portfolio, make_control)")
    parser.add_argument("--search", choices=("default", *SEARCHES), default="default",
                        help="clasp's search on the library and online paths (SEARCHES)")
    parser.add_argument("--cli-args", default="", metavar="ARGS",
                        help="more clingo options for the cli path, one string: "
                             "'-c display_paths=0 --opt-strategy=usc --opt-usc-shrink=min'")
    parser.add_argument("--worker", choices=(*PATHS, "explore", "explore-nocount"),
                        help=argparse.SUPPRESS)
    args = parser.parse_args(argv)
    if args.worker:
        return _worker(args.worker, args.cases[0], args.office_seed, args.threads, args.search,
                       args.cli_args)
    if ALIASED in args.cases and not args.worker:
        parser.error(f"{ALIASED} is measured with --aliased")
    if args.aliased:
        for mode in ("explore", "explore-nocount"):
            m = measure(mode, ALIASED, args.timeout, args.memory_gb)
            print(f"{ALIASED} {mode}: {m.seconds:.1f} s, peak {m.peak_mb:.0f} MB, {m.result or m.status}",
                  flush=True)
        return 0
    if args.write_facts is not None:
        args.write_facts.mkdir(parents=True, exist_ok=True)
        for name in args.cases:
            (args.write_facts / f"{name}.lp").write_text(make_case(name, args.office_seed).run.obs.to_text())
        return 0
    print(f"{'case':<13} {'path':<8} {'total s':>8} {'ground s':>8} {'solve s':>8} "
          f"{'step med':>8} {'step max':>8} {'steps':>6} {'cpu s':>7} {'peak MB':>8} {'places':>6} {'true':>5} status")
    for name in args.cases:
        visits = len(make_case(name, args.office_seed).run.place_of)
        print(f"# {name}: {visits} visits", flush=True)
        for path in args.paths:
            m = measure(path, name, args.timeout, args.memory_gb, args.office_seed, args.threads,
                        args.search, args.cli_args)
            print(_row(name, path, m), flush=True)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
