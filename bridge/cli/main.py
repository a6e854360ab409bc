"""Command lines of SPEC section 5: ``python -m bridge solve|explore|replay|demo``,
and ``pathmerge`` (path merging from view sequences against the abducer).

Exit codes of ``solve``: 0 a map exists, 1 no map explains the observations
(the earliest visit or step after which none can is named), 2 input error.
"""
from __future__ import annotations

import argparse
import importlib.metadata
import os
import sys
import tomllib
from pathlib import Path
from typing import Sequence

from bridge.cli import explore, pathmerge, replay, sweep, truth
from bridge.cli.common import EXIT_INPUT, run_args_problem
from bridge.cli.explore import run_explore
from bridge.cli.interrupt import EXIT_INTERRUPTED
from bridge.cli.solve import cmd_solve

PYPROJECT = Path(__file__).resolve().parents[2] / "pyproject.toml"


def _demo(args: argparse.Namespace) -> int:
    """``make demo``: the ACES exploration of SPEC section 5."""
    ns = argparse.Namespace(world="aces", out=args.out, mode="lpm", robots=1, seed=0,
                            max_travels=60, count_cap=100_000, appearance="off")
    return run_explore(ns)


def version() -> str:
    """The installed distribution's version, or pyproject.toml's in a checkout."""
    try:
        return importlib.metadata.version("ssh-abducer")
    except importlib.metadata.PackageNotFoundError:
        with open(PYPROJECT, "rb") as handle:
            return tomllib.load(handle)["project"]["version"]


def program_name() -> str:
    """``ssh-abducer`` when run as the console script, else ``python -m bridge``."""
    return "ssh-abducer" if os.path.basename(sys.argv[0]) == "ssh-abducer" else "python -m bridge"


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog=program_name(), formatter_class=argparse.RawDescriptionHelpFormatter,
        description="SSH topological map abduction: local perceptual models, axioms in ASP (clingo).",
        epilog="quick start:\n  ssh-abducer demo\n  ssh-abducer replay ../shared/data/logs/intel-corrected.log.gz "
               "--out out/intel\nterms: docs/glossary.md; contract: docs/contract.md")
    parser.add_argument("--version", action="version", version=f"%(prog)s {version()}")
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser(
        "solve", help="abduce the preferred map of a fact file",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Validate a fact file and print its preferred map, whether it is unique, and\n"
                    "(--count) the number of candidate maps.\n\n"
                    "Reads: a fact file (local topology: dstate/reverse/travel/heading facts; or views:\n"
                    "view/act facts). Writes: nothing; prints. Exit 0 a map exists, 1 no map explains\n"
                    "the observations (names the earliest visit after which none does), 2 input error.",
        epilog="example:\n  ssh-abducer solve asp/examples/aces_route.lp --count\n"
               "  ssh-abducer solve out/intel/facts.lp --online")
    p.add_argument("facts", help="fact file (SPEC section 1 or 3)")
    p.add_argument("--count", action="store_true", help="count every candidate map")
    p.add_argument("--count-cap", type=int, default=100_000, metavar="N",
                   help="stop counting at N (default 100000)")
    p.add_argument("-c", "--const", action="append", default=[], metavar="NAME=V",
                   help="set an encoding constant, e.g. -c head_tol=20")
    p.add_argument("--online", action="store_true",
                   help="add the visits one at a time on one clingo Control, as explore and replay do "
                        "(their map again from their facts.lp; far faster than single-shot on long "
                        "replays with misperception and positions)")
    p.set_defaults(run=cmd_solve)
    d = sub.add_parser(
        "demo", help="the built-in job: explore the simulated ACES floor, with pictures",
        formatter_class=argparse.RawDescriptionHelpFormatter,
        description="Explore the seed paper's simulated ACES floor (explore --world aces, seed 0).\n\n"
                    "Reads: nothing. Writes into --out (default out/demo): the outputs of explore\n"
                    "(facts.lp, map.json, pictures, map.tmap2.yaml, map.graphml, index.html).",
        epilog="example:\n  ssh-abducer demo --out out/demo")
    d.add_argument("--out", default="out/demo", help="output folder (default out/demo)")
    d.set_defaults(run=_demo)
    for command in (explore, replay, truth, pathmerge, sweep):
        command.register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    problem = run_args_problem(args)
    if problem:
        print(f"input error: {problem}", file=sys.stderr)
        return EXIT_INPUT
    try:
        return args.run(args)
    except KeyboardInterrupt:          # a second Ctrl-C: stop at once, without a traceback
        print("interrupted: stopped at once, nothing written", file=sys.stderr)
        return EXIT_INTERRUPTED
