"""CPU seconds to each model of the library's single-shot solve, up to the proven
optimum (issue 12): where a large office's time goes on a loaded machine.

The library's single-shot program (:func:`bridge.abduce.program.load_program`,
its search :data:`bridge.abduce.search.SEARCH`) is ground on a facts file and
solved in clingo's optN mode; every model prints the process's CPU seconds
(grounding included), its cost (highest priority first) and whether it is
proven optimal. The run stops at the second proven model (the optimum is then
not unique) or at ``--cap`` CPU seconds, printing the last model. Before the
solve it prints the ground size that matters: the ``may_be`` atoms (the
choices left, asp/local.lp) and the visits that are new places as facts.
Sessions 14 and 15 measured with it (docs/results/scale.md). A benchmark, not
a test::

    python benchmarks/bench_abducer.py --write-facts out/bf --cases office14
    python benchmarks/probe_single_shot.py out/bf/office14.lp --cap 90
    python benchmarks/probe_single_shot.py out/bf/office14.lp --cap 90 -c a2_next=0
    python benchmarks/probe_single_shot.py out/bf/office14.lp --cap 90 --clasp=--configuration=crafty
"""
from __future__ import annotations

import argparse
import resource
import sys
import threading
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from bridge.abduce.program import SHOW, load_program, make_control  # noqa: E402
from bridge.abduce.search import SEARCH  # noqa: E402


def cpu_s() -> float:
    """User and system CPU seconds of this process so far."""
    usage = resource.getrusage(resource.RUSAGE_SELF)
    return usage.ru_utime + usage.ru_stime


def parse_const(text: str) -> tuple[str, int]:
    """NAME=V (an integer encoding constant, as clingo's -c)."""
    name, sep, value = text.partition("=")
    if not sep or not value.lstrip("-").isdigit():
        raise argparse.ArgumentTypeError(f"-c wants NAME=INTEGER, got {text!r}")
    return name, int(value)


def stop_at_cap(ctl, cap_s: float, last: list) -> None:
    """Interrupt the solve once this process has used ``cap_s`` CPU seconds."""
    while cpu_s() <= cap_s:
        time.sleep(0.5)
    print(f"cap {cap_s:.0f} s CPU reached at {cpu_s():.1f} s; last model {last[0]}", flush=True)
    ctl.interrupt()


def probe(facts: Path, cap_s: float, consts: dict[str, int], clasp: list[str] | None = None) -> None:
    """Ground ``facts`` with the library's program and print each model as it
    comes; ``clasp``: more clasp options after the library's search (they win)."""
    ctl = make_control(consts, [*SEARCH, *(clasp or [])])
    load_program(ctl, online=False, extra=SHOW)
    ctl.load(str(facts))
    ctl.ground([("base", [])])
    may_be = sum(1 for _ in ctl.symbolic_atoms.by_signature("may_be", 3))
    new_places = sum(1 for a in ctl.symbolic_atoms.by_signature("at_place", 3)
                     if a.is_fact and a.symbol.arguments[0] == a.symbol.arguments[1])
    print(f"ground {cpu_s():.1f} s CPU; may_be {may_be}; new places as facts {new_places}", flush=True)
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    last: list = [None]
    threading.Thread(target=stop_at_cap, args=(ctl, cap_s, last), daemon=True).start()
    proven = 0
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            last[0] = (list(model.cost), model.optimality_proven)
            print(f"{cpu_s():.1f} s CPU: cost {list(model.cost)}, proven {model.optimality_proven}", flush=True)
            proven += model.optimality_proven
            if proven >= 2:
                break
    print(f"total {cpu_s():.1f} s CPU; {'not unique' if proven >= 2 else 'unique' if proven else 'not proven'}")


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("facts", type=Path, help="a facts file (SPEC section 1)")
    ap.add_argument("--cap", type=float, default=90.0, help="stop after this many CPU seconds (default 90)")
    ap.add_argument("-c", "--const", type=parse_const, action="append", default=[],
                    help="an encoding constant NAME=V, e.g. a2_next=0")
    ap.add_argument("--clasp", action="append", default=[], metavar="OPTION",
                    help="a clasp option after the library's search, e.g. --clasp=--configuration=crafty")
    args = ap.parse_args(argv)
    if not args.facts.is_file():
        print(f"{args.facts}: no such facts file", file=sys.stderr)
        return 2
    probe(args.facts, args.cap, dict(args.const), args.clasp)
    return 0


if __name__ == "__main__":
    sys.exit(main())
