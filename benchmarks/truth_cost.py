"""The cost (places, paths) of an office's true map under the SPEC's preference
(issue 12, session 10): is the best model a solver reports the truth's cost,
so that only a proof is missing?

The library's single-shot program (:func:`bridge.abduce.program.load_program`,
the library's ``#show``) is ground on the office's facts and solved once with
every ``at_place(V, P, R)`` of the true map (place and rotation of every
visit, :class:`bridge.synthetic.graphrun.Run`) as an assumption, in clingo's
opt-mode enum (no optimisation, the cost of the one model is printed). A
benchmark, not a test::

    python benchmarks/truth_cost.py office14
    python benchmarks/truth_cost.py office10 --office-seed 11
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import clingo

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from bench_abducer import CASES, make_case  # noqa: E402

from bridge.abduce.program import SHOW, load_program, make_control  # noqa: E402


def truth_cost(case: str, office_seed: int | None = None) -> list[int] | None:
    """The true map's cost vector (highest priority first), or None when the
    true map is no model (an axiom rules it out)."""
    run = make_case(case, office_seed).run
    place, rotation = run.true_place_names(), run.true_rotations()
    ctl = make_control(None)
    load_program(ctl, online=False, extra=SHOW)
    ctl.add("base", [], run.obs.to_text())
    ctl.ground([("base", [])])
    ctl.configuration.solve.opt_mode = "enum"
    truth = [(clingo.Function("at_place", [clingo.Number(v), clingo.Number(place[v]),
                                            clingo.Number(rotation[v])]), True) for v in place]
    with ctl.solve(yield_=True, assumptions=truth) as handle:
        for model in handle:
            return list(model.cost)
    return None


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("case", choices=[c for c in CASES if c.startswith("office")])
    parser.add_argument("--office-seed", type=int, metavar="S")
    args = parser.parse_args(argv)
    cost = truth_cost(args.case, args.office_seed)
    print(f"{args.case}: true map's cost {cost}" if cost is not None
          else f"{args.case}: the true map is no model")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
