"""Where one slow online step spends its time (issue 12).

The online abducer (:class:`bridge.abduce.abducer.IncrementalAbducer`)
re-optimises after every visit. On the large offices of
``benchmarks/bench_abducer.py`` a few steps take seconds to minutes. This
script feeds the visits before step S (solving only the last of them, whose
optimum is the bound below), then takes step S apart:

1. the optimisation itself: when each improving model comes, when the
   optimum is found and when it is proven (clasp's choices);
2. the proof of the first level alone: the places of step S capped at the optimum of step S-1
   (an external constraint), and each way visit S can be (a new place, or an
   earlier place under a rotation: its ``at_place`` atoms) tried as an
   assumption, each with its time and choices, UNSAT when no map with that
   many places puts the visit there;
3. the proof of the second level alone: no map with the optimum's places
   and one path fewer.

A benchmark, not a test: it prints what it measures::

    python benchmarks/profile_online_step.py out/bf/office14.lp 192
    python benchmarks/bench_abducer.py --write-facts out/bf --cases office14   # the facts
"""
from __future__ import annotations

import argparse
import sys
import threading
import time
from pathlib import Path

import clingo

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bridge.abduce.abducer import IncrementalAbducer  # noqa: E402
from bridge.facts.schema import parse_file  # noqa: E402


def _choices(ctl: clingo.Control) -> int:
    return int(ctl.statistics["solving"]["solvers"]["choices"])


def _timed(ctl: clingo.Control, timeout: float, **kwargs) -> tuple[str, float, int]:
    """One solve with an interrupt after ``timeout`` s: result, seconds, choices."""
    timer = threading.Timer(timeout, ctl.interrupt)
    start = time.perf_counter()
    timer.start()
    result = ctl.solve(**kwargs)
    timer.cancel()
    state = "SAT" if result.satisfiable else "UNSAT" if result.unsatisfiable else "unknown (timeout)"
    return state, time.perf_counter() - start, _choices(ctl)


def optimise(ctl: clingo.Control, timeout: float) -> list[int]:
    """The step's optimisation as the abducer runs it (optN), model by model;
    the proven optimum (places, paths), or [] at the timeout."""
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    timer = threading.Timer(timeout, ctl.interrupt)
    start = time.perf_counter()
    timer.start()
    optimum: list[int] = []
    with ctl.solve(yield_=True) as handle:
        for n, model in enumerate(handle, 1):
            seconds = time.perf_counter() - start
            if model.optimality_proven:
                optimum = list(model.cost)
                print(f"  optimum {optimum} proven at {seconds:.2f} s (model {n})", flush=True)
                break
            print(f"  model {n} at {seconds:.2f} s: cost {list(model.cost)}", flush=True)
    timer.cancel()
    print(f"  optimisation: {time.perf_counter() - start:.2f} s, {_choices(ctl)} choices", flush=True)
    return optimum


def paths_proof(ctl: clingo.Control, places: int, paths: int, timeout: float) -> None:
    """The second level alone: no map with at most ``places`` places and
    fewer than ``paths`` paths (asp/preference.lp's priority-1 sum)."""
    ctl.add("profile_paths", [], f"#external profile_paths.\n"
                                 f":- profile_paths, #count{{ T : new_place(T) }} > {places}.\n"
                                 f":- profile_paths, #sum{{ F,T,f : fragments(T,F) ; "
                                 f"-1,T,s : new_segment(T) }} >= {paths}.\n")
    ctl.ground([("profile_paths", [])])
    ctl.assign_external(clingo.Function("profile_paths"), True)
    ctl.configuration.solve.opt_mode = "ignore"
    ctl.configuration.solve.models = 1
    state, seconds, choices = _timed(ctl, timeout)
    print(f"  at most {places} places and {paths - 1} paths: {state} in {seconds:.2f} s, "
          f"{choices} choices", flush=True)


def proof_by_candidate(ctl: clingo.Control, step: int, places: int, timeout: float) -> None:
    """Each at_place atom of ``step`` as an assumption, places capped at ``places``."""
    cap = clingo.Function("profile_cap")
    ctl.add("profile_cap", [], f"#external profile_cap.\n"
                               f":- profile_cap, #count{{ T : new_place(T) }} > {places}.\n")
    ctl.ground([("profile_cap", [])])
    ctl.assign_external(cap, True)
    ctl.configuration.solve.opt_mode = "ignore"
    ctl.configuration.solve.models = 1
    atoms = [a.symbol for a in ctl.symbolic_atoms.by_signature("at_place", 3)
             if a.symbol.arguments[0].number == step]
    print(f"  visit {step} may be: {', '.join(str(a) for a in atoms)}", flush=True)
    for atom in atoms:
        state, seconds, choices = _timed(ctl, timeout, assumptions=[(atom, True)])
        print(f"  {atom} with at most {places} places: {state} in {seconds:.2f} s, {choices} choices",
              flush=True)
    ctl.assign_external(cap, False)


def _fed(obs, visits: list[int]) -> tuple[IncrementalAbducer, object]:
    """An abducer with the visits before the last solved (the last one's
    optimum is the bound) and the last one ground, not solved."""
    abducer = IncrementalAbducer()
    before = None
    for v in visits[:-1]:
        result = abducer.add_visit(obs.for_visit(v), solve=v == visits[-2])
        before = result if result is not None else before
    abducer.add_visit(obs.for_visit(visits[-1]), solve=False)
    return abducer, before


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("facts", type=Path)
    parser.add_argument("step", type=int, help="the visit whose online step is taken apart")
    parser.add_argument("--timeout", type=float, default=120.0, help="seconds per solve")
    args = parser.parse_args(argv)
    obs = parse_file(str(args.facts))
    visits = [v for v in obs.visits() if v <= args.step]
    if args.step not in visits or len(visits) < 2:
        parser.error(f"{args.facts}: no visit {args.step} after a first visit")
    # Two fresh abducers: what the optimisation learns would make the proof after it free.
    abducer, before = _fed(obs, visits)
    if before is None or before.map is None:
        print(f"no map of the visits before {args.step}")
        return 1
    print(f"visits before {args.step}: optimum {list(before.cost)} (places, paths)", flush=True)
    print(f"step {args.step}, as the online abducer solves it:", flush=True)
    optimum = optimise(abducer.control, args.timeout)
    abducer, _ = _fed(obs, visits)
    print(f"step {args.step}, the proof of the places (no map with the places of step "
          f"{visits[-2]}), each way the visit can be:", flush=True)
    proof_by_candidate(abducer.control, args.step, before.cost[0], args.timeout)
    if len(optimum) == 2:
        abducer, _ = _fed(obs, visits)
        print(f"step {args.step}, the proof of the paths (places at the optimum):", flush=True)
        paths_proof(abducer.control, optimum[0], optimum[1], args.timeout)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
