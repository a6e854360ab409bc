"""Where an exploration spends its time, visit by visit (issue 13, session 11).

Explores a world as ``python -m bridge sweep`` does (one robot, LPM mode,
``count=False``, the landed noise, ``--max-travels``) and prints one line per
visit: the CPU seconds of the travel that arrived there (driving and
perception, ``SimRobotAgent.depart``), of the abducer's solves for it (how
many, and their clingo conflicts), and the preferred map's size. With
``--facts DIR`` it also writes each visit's facts so far (``DIR/obs_V.lp``).
``--replay FACTS --visit V`` explores nothing: it feeds FACTS to the
explorer's abducer visit by visit, solving after each as the explorer does,
and prints visit V's solve model by model (CPU seconds, cost, proven
optimal), to see whether the time goes to finding the map or to proving it
(``--strategy usc``: clasp's core-guided optimisation instead).
A benchmark, not a test: it asserts nothing. Develop worlds only.

    PYTHONPATH=. .venv/bin/python benchmarks/profile_explore_steps.py random-office:6:12001 [--facts DIR]
    PYTHONPATH=. .venv/bin/python benchmarks/profile_explore_steps.py --replay DIR/obs_74.lp --visit 74 [--strategy usc]
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from bridge.abduce import abducer as abducer_mod  # noqa: E402
from bridge.abduce.abducer import IncrementalAbducer  # noqa: E402
from bridge.agents import explore  # noqa: E402
from bridge.agents.robot import SimRobotAgent  # noqa: E402
from bridge.facts.schema import Observations, parse_file  # noqa: E402
from sim.worlds import load  # noqa: E402


class Steps:
    """CPU seconds and conflicts of the current visit's parts."""

    def __init__(self) -> None:
        self.travel = 0.0
        self.solves: list[tuple[float, int]] = []

    def install(self, facts: Path | None) -> None:
        """Wrap the travel, the solves and the online step (one line per visit)."""
        depart, solve, step = SimRobotAgent.depart, abducer_mod.solve_preferred, explore.add_visit_online

        def timed_depart(agent, *args, **kwargs):
            start = time.process_time()
            try:
                return depart(agent, *args, **kwargs)
            finally:
                self.travel += time.process_time() - start

        def timed_solve(ctl, *args, **kwargs):
            start = time.process_time()
            result = solve(ctl, *args, **kwargs)
            self.solves.append((time.process_time() - start,
                                int(ctl.statistics["solving"]["solvers"]["conflicts"])))
            return result

        def visit(abducer, part, **kwargs):
            v = part.visits()[0]
            if facts is not None:
                so_far = Observations()
                so_far.extend(kwargs.get("so_far") or Observations())
                so_far.extend(part)
                (facts / f"obs_{v}.lp").write_text(so_far.to_text())
            result, kept, split = step(abducer, part, **kwargs)
            topo = result.map
            print(f"visit {v:3d}: travel {self.travel:6.2f} s, {len(self.solves)} solve(s) "
                  f"{sum(s for s, _ in self.solves):7.2f} s, conflicts {[c for _, c in self.solves]}, "
                  f"{'no map' if topo is None else f'{topo.num_places} places'}"
                  f"{', limited' if result.limited else ''}{', split' if split else ''}", flush=True)
            self.travel, self.solves = 0.0, []
            return result, kept, split

        SimRobotAgent.depart = timed_depart
        abducer_mod.solve_preferred = timed_solve
        explore.add_visit_online = visit


def replay(facts: str, visit: int, strategy: str) -> None:
    """Visit ``visit``'s solve of ``facts``, model by model (see the module text)."""
    obs = parse_file(facts)
    abducer = IncrementalAbducer()
    if strategy:
        abducer.set_opt_strategy(strategy)
    for v in obs.visits():
        abducer.add_visit(obs.for_visit(v), solve=v < visit)
        if v == visit:
            break
    ctl = abducer.control
    ctl.configuration.solve.opt_mode, ctl.configuration.solve.models = "optN", 0
    start, proven = time.process_time(), 0
    with ctl.solve(yield_=True) as handle:
        for n, model in enumerate(handle, 1):
            proven += model.optimality_proven
            print(f"model {n} at {time.process_time() - start:.2f} s: cost {model.cost}, "
                  f"proven optimal {model.optimality_proven}", flush=True)
            if proven >= 2:
                break
    print(f"visit {visit}: {time.process_time() - start:.2f} s, "
          f"{int(ctl.statistics['solving']['solvers']['conflicts'])} conflicts")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("world", nargs="?")
    ap.add_argument("--max-travels", type=int, default=150)
    ap.add_argument("--facts", help="write each visit's facts so far into this folder")
    ap.add_argument("--replay", metavar="FACTS", help="explore nothing: replay FACTS up to --visit")
    ap.add_argument("--visit", type=int, default=0)
    ap.add_argument("--strategy", default="", help="clasp's optimisation strategy for --replay (bb, usc)")
    args = ap.parse_args(argv)
    if args.replay:
        replay(args.replay, args.visit, args.strategy)
        return 0
    if not args.world:
        ap.error("a world, or --replay FACTS")
    facts = Path(args.facts) if args.facts else None
    if facts is not None:
        facts.mkdir(parents=True, exist_ok=True)
    Steps().install(facts)
    run = explore.explore_world(load(args.world), seed=0, max_travels=args.max_travels, count=False,
                                cap=1000, out=None)
    print(f"stopped: {run.stopped}; {len(run.visits)} visits, {len(run.obs.travels)} travels")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
