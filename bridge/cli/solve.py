"""``python -m bridge solve FACTS.lp``: validate, solve, print the preferred
map and whether it is unique (exit 0), or name the earliest visit after which
no map explains the observations (exit 1); exit 2 on an input error."""
from __future__ import annotations

import argparse
import sys

from bridge.abduce.abducer import solve
from bridge.abduce.online import abduce_online, earliest_failure
from bridge.abduce.progress import console, finish
from bridge.abduce.topomap import Result
from bridge.abduce.views import print_solution
from bridge.cli.common import EXIT_INPUT, EXIT_MAP, EXIT_NO_MAP, load_checked, parse_consts
from bridge.facts.schema import FactFileError
from bridge.facts.syntax import declared_consts, read_fact_text
from bridge.report.summary import describe_map


def cmd_solve(args: argparse.Namespace) -> int:
    """Validate, solve, print the preferred map and whether it is unique."""
    try:
        obs = load_checked(args.facts)
        # the constants the file records (a run's facts.lp), then -c on top
        consts = {**declared_consts(read_fact_text(args.facts)), **parse_consts(args.const)}
    except (FactFileError, ValueError) as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    if obs.mode == "views":
        if args.online:
            print(f"input error: {args.facts}: --online is for local-topology facts, not views",
                  file=sys.stderr)
            return EXIT_INPUT
        return print_solution(obs, count=args.count, cap=args.count_cap,
                                            consts=consts)
    result = (_solve_online(obs, args.count, args.count_cap, consts) if args.online
              else solve(obs, count=args.count, cap=args.count_cap, consts=consts))
    if result.map is None:
        bad = earliest_failure(obs, consts)
        print(f"no map explains the observations: none exists after visit {bad} "
              f"(visits 0..{bad - 1 if bad else 0} still have one)" if bad else
              "no map explains the observations")
        return EXIT_NO_MAP
    print("preferred map: " + describe_map(result.map))
    print("unique: " + ("yes" if result.unique else
                        f"no (at least {len(result.optimal)} optimal maps)"))
    if args.count:
        more = " (cap reached: a lower bound)" if result.capped else ""
        print(f"candidate maps: {result.candidates}{more}")
    return EXIT_MAP


def _solve_online(obs, count: bool, cap: int, consts: dict[str, int]) -> Result:
    """The visits added one at a time (bridge.abduce.online.abduce_online, a
    progress bar on a terminal); the trace splits it needed, said."""
    out = console(len(obs.visits()), "visits")
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], count=count, cap=cap,
                        consts=consts, out=out if out is not sys.stdout else None)
    finish(out)
    if run.cuts:
        print(f"trace split at visit(s) {run.cuts} (no map explained them as one trace)")
    return run.result
