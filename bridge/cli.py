"""Command lines of SPEC section 5: ``python -m bridge solve|explore|replay|demo``,
and ``pathmerge`` (issue 6: path merging from view sequences against the abducer).

Exit codes of ``solve``: 0 a map exists, 1 no map explains the observations
(the earliest visit or step after which none can is named), 2 input error.
"""
from __future__ import annotations

import argparse
import sys
from typing import Callable, Sequence

from bridge.schema import FactFileError, Observations, parse_file
from bridge.validate import describe_errors, validate

EXIT_MAP, EXIT_NO_MAP, EXIT_INPUT = 0, 1, 2


def _consts(pairs: Sequence[str]) -> dict[str, int]:
    """``-c name=value`` pairs as a dictionary (integers only)."""
    out: dict[str, int] = {}
    for pair in pairs:
        name, sep, value = pair.partition("=")
        if not sep or not name.isidentifier():
            raise ValueError(f"-c {pair!r}: expected NAME=INTEGER")
        try:
            out[name] = int(value)
        except ValueError:
            raise ValueError(f"-c {pair!r}: {value!r} is not an integer") from None
    return out


def load_checked(path: str) -> Observations:
    """Parse and validate a fact file; raise ValueError with every problem."""
    obs = parse_file(path)
    errors = validate(obs)
    if errors:
        raise ValueError(f"{path}: " + describe_errors(errors))
    if not obs.dstates and not obs.views:
        raise ValueError(f"{path}: no dstate/3 or view/2 facts: nothing to map")
    return obs


def cmd_solve(args: argparse.Namespace) -> int:
    """Validate, solve, print the preferred map and whether it is unique."""
    try:
        obs = load_checked(args.facts)
        consts = _consts(args.const)
    except (FactFileError, ValueError) as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return EXIT_INPUT
    if obs.mode == "views":
        from bridge import views_abducer
        return views_abducer.print_solution(obs, count=args.count, cap=args.count_cap,
                                            consts=consts)
    from bridge.abducer import earliest_failure, solve
    from bridge.report import describe_map
    result = solve(obs, count=args.count, cap=args.count_cap, consts=consts)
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


def _demo(args: argparse.Namespace) -> int:
    """``make demo``: the ACES exploration of SPEC section 5."""
    from bridge.explore_cli import run_explore
    ns = argparse.Namespace(world="aces", out=args.out, mode="lpm", robots=1, seed=0,
                            max_travels=60, count_cap=100_000, appearance="off")
    return run_explore(ns)


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m bridge",
                                     description="SSH topological map abduction")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("solve", help="abduce the preferred map of a fact file")
    p.add_argument("facts", help="fact file (SPEC section 1 or 3)")
    p.add_argument("--count", action="store_true", help="count every candidate map")
    p.add_argument("--count-cap", type=int, default=100_000, metavar="N",
                   help="stop counting at N (default 100000)")
    p.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V",
                   help="set an encoding constant, e.g. -c head_tol=20")
    p.set_defaults(run=cmd_solve)
    d = sub.add_parser("demo", help="the built-in job: explore the simulated ACES floor, with pictures")
    d.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    d.set_defaults(run=_demo)
    for register in _EXTRA_COMMANDS:
        register(sub)
    return parser


#: Other modules add subcommands here (explore, replay, demo).
def _register_explore(sub: argparse._SubParsersAction) -> None:
    from bridge.explore_cli import register
    register(sub)


def _register_replay(sub: argparse._SubParsersAction) -> None:
    from bridge.replay import register
    register(sub)


def _register_pathmerge(sub: argparse._SubParsersAction) -> None:
    from bridge.pathmerge_cli import register
    register(sub)


_EXTRA_COMMANDS: list[Callable[[argparse._SubParsersAction], None]] = [_register_explore,
                                                                        _register_replay,
                                                                        _register_pathmerge]


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "count_cap", 1) < 1:
        print("input error: --count-cap must be at least 1", file=sys.stderr)
        return EXIT_INPUT
    return args.run(args)
