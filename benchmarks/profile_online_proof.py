"""Where a slow online step's time goes: finding the optimum or proving it
(issue 12, session 10), and an implied lower bound that was tried against it.

For each online step of an office (:class:`~bridge.abduce.abducer.IncrementalAbducer`,
one visit per step, solved as ``solve_preferred`` does: opt-mode optN, stop at
the second optimal model) it prints the step's CPU seconds, the CPU seconds at
which the last model that was not yet proven optimal came (the optimum's cost
is then known), the optimum's cost and how many optimal models were seen (1 or
2: unique or not), and a short digest of the first optimal map's ``at_place``
atoms (so two runs can be compared map for map).

``--bound``: before each step's solve, add the previous step's optimum as an
implied lower bound. Every model of step t, restricted to the visits before t,
is a model of step t-1 (each step's rules define atoms of that step only), so
the cost of the earlier visits' minimize literals is lexicographically at
least the previous optimum. The bound is added through clingo's backend as
weight rules over those literals (read with an observer), under a fresh
external that is assumed true for this step and released after it. It cannot
change an optimum's cost or uniqueness (it removes no optimal model); among
equally good maps the one found first may differ. Measured in session 10: it
made steps slower, not faster (docs/results/scale.md, "Issue 12, session 10"). A
benchmark, not a test::

    python benchmarks/profile_online_proof.py office14 --cpu 150
    python benchmarks/profile_online_proof.py office10 --cpu 60 --bound
    python benchmarks/profile_online_proof.py office14 --cpu 400 --split-at 214
    python benchmarks/profile_online_proof.py office14 --cpu 150 --preferred [--no-step-bound]

``--preferred``: each step solved by the abducer itself (``IncrementalAbducer.preferred``,
with its step bound, bridge.abduce.stepbound, unless ``--no-step-bound``); the line
then says whether the bound answered the step.
"""
from __future__ import annotations

import argparse
import hashlib
import statistics
import sys
import time
from pathlib import Path

import clingo

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_abducer import CASES, make_case  # noqa: E402

from bridge.abduce.abducer import IncrementalAbducer  # noqa: E402

Literals = list[tuple[int, int]]


class MinimizeObserver:
    """Every ground minimize literal with its weight, by priority."""

    def __init__(self) -> None:
        self.levels: dict[int, Literals] = {}

    def minimize(self, priority: int, literals: Literals) -> None:
        self.levels.setdefault(priority, []).extend(literals)


def add_bound(ctl: clingo.Control, levels: dict[int, Literals], cost: list[int],
              top: int | None = None) -> int:
    """Constraints saying that the cost of ``levels``' literals is lexicographically
    at least ``cost`` (priorities high to low; only the ``top`` highest levels
    when given), under a fresh external atom that is returned (assume it true
    to use them, release it afterwards)."""
    with ctl.backend() as backend:
        guard = backend.add_atom()
        backend.add_external(guard, clingo.TruthValue.Free)
        above: list[int] = []   # levels strictly above their bound
        for priority, bound in list(zip(sorted(levels, reverse=True), cost))[:top]:
            lits = levels[priority]
            offset = sum(w for _, w in lits if w < 0)   # w*l = w + |w|*(not l) for w < 0
            body = [(lit, w) if w > 0 else (-lit, -w) for lit, w in lits if w != 0]
            at_least = backend.add_atom()
            backend.add_weight_rule([at_least], bound - offset, body)
            backend.add_rule([], [guard, *(-a for a in above), -at_least])
            more = backend.add_atom()
            backend.add_weight_rule([more], bound + 1 - offset, body)
            above.append(more)
    return guard


def solve_step(ctl: clingo.Control, assumptions: list[int]) -> tuple[float, float, float, list[int] | None, int, str]:
    """One step's solve: CPU s in all, CPU s at the last model not yet proven
    optimal, CPU s at the first optimal model (the optimum proven), the optimum's cost, the optimal models seen (at most 2), and a
    digest of the first optimal map."""
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    start = time.process_time()
    last, cost, seen, digest, first = start, None, 0, "", start
    with ctl.solve(yield_=True, assumptions=assumptions) as handle:
        for model in handle:
            if not model.optimality_proven:
                last = time.process_time()
                continue
            seen += 1
            if seen == 1:
                first = time.process_time()
                cost = list(model.cost)
                atoms = sorted(str(s) for s in model.symbols(shown=True) if s.name == "at_place")
                digest = hashlib.md5(" ".join(atoms).encode()).hexdigest()[:8]
            if seen >= 2:
                break
    return time.process_time() - start, last - start, first - start, cost, seen, digest


def split_step(ctl: clingo.Control, v: int) -> None:
    """Step ``v`` solved once per value of its own choice, as assumptions: the
    visit a new place, the visit at an earlier place, and at each candidate
    place alone (which part of a slow step's proof is slow; session 12)."""
    atoms = [a.symbol for a in ctl.symbolic_atoms.by_signature("at_place", 3)
             if a.symbol.arguments[0].number == v]
    new = clingo.Function("at_place", [clingo.Number(v), clingo.Number(v), clingo.Number(0)])
    branches = [("new place", [(new, True)]), ("joins", [(new, False)])]
    for p in sorted({a.arguments[1].number for a in atoms} - {v}):
        branches.append((f"at place {p}", [(a, False) for a in atoms if a.arguments[1].number != p]))
    for name, assumptions in branches:
        total, found, proven, cost, seen, _ = solve_step(ctl, assumptions)
        print(f"split {v} {name}: cpu {total:.3f} last-model-at {found:.3f} cost {cost} optimal {seen}",
              flush=True)


def run_preferred(obs, cpu: float, step_bound: bool) -> None:
    """Every step as the abducer solves it (``preferred``): CPU s, cost, unique,
    whether the step bound answered, and a digest of the map's grouping."""
    abducer = IncrementalAbducer(step_bound=step_bound)
    began, steps = time.process_time(), []
    for v in obs.visits():
        abducer.add_visit(obs.for_visit(v), solve=False)
        used, start = abducer._bound.used + abducer._bound.stopped, time.process_time()
        result = abducer.preferred()
        total = time.process_time() - start
        steps.append(total)
        places = sorted(result.map.place_of.items()) if result.map else []
        digest = hashlib.md5(str(places).encode()).hexdigest()[:8]
        print(f"step {v} cpu {total:.3f} cost {list(result.cost)} unique {result.unique} "
              f"bound {abducer._bound.used + abducer._bound.stopped > used} map {digest}", flush=True)
        if time.process_time() - began > cpu:
            break
    print(f"steps {len(steps)} median {statistics.median(steps):.3f} max {max(steps):.2f} "
          f"total {sum(steps):.1f} (CPU s); answered at the bound {abducer._bound.used}, "
          f"stopped at it {abducer._bound.stopped}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", choices=[c for c in CASES if c.startswith("office")])
    parser.add_argument("--office-seed", type=int, metavar="S")
    parser.add_argument("--cpu", type=float, default=120.0, help="stop after this many CPU seconds")
    parser.add_argument("--bound", action="store_true", help="the previous optimum as a lower bound")
    parser.add_argument("--bound-levels", type=int, metavar="N",
                        help="with --bound, bound only the N highest levels (1: the places)")
    parser.add_argument("--split-at", type=int, metavar="V",
                        help="at step V, first solve once per value of visit V's choice (split_step), then stop")
    parser.add_argument("--opt-strategy", metavar="S", help="clasp's --opt-strategy for every step (usc,oll ...)")
    parser.add_argument("--clasp", nargs="*", default=[], metavar="OPT=VALUE",
                        help="clasp options for every step, as configuration.solver keys (opt_usc_shrink=bin)")
    parser.add_argument("--preferred", action="store_true", help="each step as the abducer solves it")
    parser.add_argument("--no-step-bound", action="store_true", help="with --preferred: the step bound off")
    args = parser.parse_args(argv)
    obs = make_case(args.case, args.office_seed).run.obs
    if args.preferred:
        run_preferred(obs, args.cpu, not args.no_step_bound)
        return 0
    abducer = IncrementalAbducer()
    ctl = abducer.control
    if args.opt_strategy:
        ctl.configuration.solver.opt_strategy = args.opt_strategy
    for item in args.clasp:
        key, _, value = item.partition("=")
        setattr(ctl.configuration.solver, key, value)
    observer = MinimizeObserver()
    ctl.register_observer(observer)   # base is ground already and has no minimize literal
    previous: tuple[dict[int, Literals], list[int]] | None = None
    began, steps = time.process_time(), []
    for v in obs.visits():
        abducer.add_visit(obs.for_visit(v), solve=False)
        if v == args.split_at:
            split_step(ctl, v)
        guard = add_bound(ctl, *previous, args.bound_levels) if args.bound and previous else None
        total, found, proven, cost, seen, digest = solve_step(ctl, [guard] if guard else [])
        if guard:
            with ctl.backend() as backend:
                backend.add_external(guard, clingo.TruthValue.Release)
        if cost is not None:
            previous = ({p: list(l) for p, l in observer.levels.items()}, cost)
        steps.append(total)
        print(f"step {v} cpu {total:.3f} last-model-at {found:.3f} proven-at {proven:.3f} cost {cost} optimal {seen} map {digest}",
              flush=True)
        if time.process_time() - began > args.cpu or v == args.split_at:
            break
    print(f"steps {len(steps)} median {statistics.median(steps):.3f} max {max(steps):.2f} "
          f"total {sum(steps):.1f} (CPU s)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
