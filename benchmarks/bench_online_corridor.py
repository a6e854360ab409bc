"""Per-step cost of the online abducer on a corridor driven back and forth (issue 12).

Every visit of the corridor after the first two is at one of its two places,
so a step whose cost grows with the earlier visits of its place grows with
the whole run. This drives
:class:`~bridge.abduce.abducer.IncrementalAbducer` over ``corridor_world``
of ``benchmarks/bench_abducer.py`` (the same facts as its ``corridorM``
cases) and prints, every ``--every`` visits, the step's time split into
grounding (``add_visit(solve=False)``), solving with the decoding of the
preferred map (``preferred()``), both CPU seconds of this process (the
machine is shared: wall time varies with the load), and the size of what the step added to the
ground program (clingo's ``problem.lp`` atoms and rules, accumulated over
steps, as differences), then a summary: medians over the first and the
last tenth of the visits. A benchmark, not a test: it asserts nothing::

    python benchmarks/bench_online_corridor.py --travels 300
    python benchmarks/bench_online_corridor.py --travels 1000 --every 100
"""
from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path
from typing import NamedTuple

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from benchmarks.bench_abducer import corridor_world  # noqa: E402
from bridge.abduce.abducer import IncrementalAbducer  # noqa: E402
from bridge.synthetic.graphrun import simulate  # noqa: E402


class Step(NamedTuple):
    """One online step: its visit, seconds grounding and solving, what it ground."""

    visit: int
    ground_s: float
    solve_s: float
    atoms: int
    rules: int
    places: int


def _lp(abducer: IncrementalAbducer) -> tuple[int, int]:
    """Atoms and rules of the ground program so far (clingo's statistics)."""
    lp = abducer.control.statistics["problem"]["lp"]
    return int(lp["atoms"]), int(lp["rules"])


def drive(travels: int, every: int = 0) -> list[Step]:
    """The corridor driven ``travels`` times, one online step per visit
    (every ``every``-th step printed as it comes, when ``every``)."""
    run = simulate(corridor_world(), [[v % 2 for v in range(travels + 1)]], seed=0)
    abducer = IncrementalAbducer()
    steps: list[Step] = []
    before = (0, 0)
    for v in run.obs.visits():
        start = time.process_time()
        abducer.add_visit(run.obs.for_visit(v), solve=False)
        grounded = time.process_time()
        result = abducer.preferred()
        solved = time.process_time()
        now = _lp(abducer)
        steps.append(Step(v, grounded - start, solved - grounded, now[0] - before[0],
                          now[1] - before[1], result.map.num_places if result.map else -1))
        before = now
        if every and (v % every == 0 or v == travels):
            print(_line(steps[-1]), flush=True)
    return steps


def _line(s: Step) -> str:
    return (f"{s.visit:>6} {s.ground_s:>9.4f} {s.solve_s:>9.4f} {s.ground_s + s.solve_s:>9.4f} "
            f"{s.atoms:>7} {s.rules:>7} {s.places:>6}")


def summary(steps: list[Step]) -> str:
    """Medians of the first and the last tenth of the steps (after visit 10)."""
    tenth = max(1, len(steps) // 10)
    parts = []
    for label, chunk in (("first", steps[10:10 + tenth]), ("last", steps[-tenth:])):
        if not chunk:
            continue
        parts.append(f"{label} tenth (visits {chunk[0].visit}-{chunk[-1].visit}): "
                     f"median step {statistics.median(s.ground_s + s.solve_s for s in chunk):.4f} s "
                     f"(ground {statistics.median(s.ground_s for s in chunk):.4f}, "
                     f"solve {statistics.median(s.solve_s for s in chunk):.4f}), "
                     f"median atoms {statistics.median(s.atoms for s in chunk):.0f}, "
                     f"rules {statistics.median(s.rules for s in chunk):.0f}")
    total = sum(s.ground_s + s.solve_s for s in steps)
    worst = max(steps, key=lambda s: s.ground_s + s.solve_s)
    parts.append(f"total {total:.2f} s, max step {worst.ground_s + worst.solve_s:.4f} s "
                 f"(visit {worst.visit}), places at the end {steps[-1].places}")
    return "\n".join(parts)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--travels", type=int, default=300, help="travels back and forth")
    parser.add_argument("--every", type=int, default=25, help="print every N-th visit")
    args = parser.parse_args(argv)
    if args.travels < 1 or args.every < 1:
        parser.error("--travels and --every must be at least 1")
    print(f"{'visit':>6} {'ground s':>9} {'solve s':>9} {'step s':>9} {'atoms':>7} {'rules':>7} "
          f"{'places':>6}", flush=True)
    print(summary(drive(args.travels, args.every)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
