"""Appearance facts (extension A9) on ACES: candidate and optimal maps with and without them.

ACES is symmetric: local topology alone folds the seed's 14-travel route onto
its 180-degree image (5 places), headings (A7) unfold it, and two robots whose
odometry frames are unrelated can be merged in as many ways as the floor has
rotations. Panoramas from ``sim.camera`` at every visit (the simulator's ACES,
whose walls have colours, doors and posters) give ``looks_same`` /
``looks_different`` facts (``bridge/appearance.py``), which the abducer uses
as a hard constraint (``-c appearance=1``) or a soft preference
(``appearance=2``).

Tables printed:

1. the single ``aces_route`` example (``bridge.synthetic.examples``, perfect odometry):
   candidate maps, the preferred map, how many optimal maps, whether it is
   the true map, for local topology alone (A1-A6), with A7, and with
   appearance hard / soft (each with and without A7);
2. two robots in unrelated frames (``bridge.synthetic.graphrun.simulate`` with
   ``frames_deg`` and ``schedule="round_robin"``): the same rows;
3. the facts against the truth at several position-noise levels, and what
   a wrong ``looks_different`` does to hard and soft mode.

``python benchmarks/bench_appearance.py [--seed S] [--cap N] [--quick]``
"""
from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path
from typing import Sequence

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

import clingo  # noqa: E402

from bridge.abduce.abducer import count_models
from bridge.abduce.program import SHOW, load_program, make_control  # noqa: E402
from bridge.abduce.topomap import Decoder
from bridge.facts.appearance import fact_accuracy  # noqa: E402
from bridge.facts.schema import Observations  # noqa: E402
from bridge.synthetic.acesgrid import aces_grid  # noqa: E402
from bridge.synthetic.appearance_runs import aces_place_map, run_appearance
from bridge.synthetic.examples import ACES_ROUTE, examples  # noqa: E402
from bridge.synthetic.graphrun import Run, simulate  # noqa: E402
from sim.worlds import load  # noqa: E402

#: (row label, clingo constants)
SETTINGS: tuple[tuple[str, dict[str, int]], ...] = (
    ("local topology alone (A1-A6)", {"a7": 0, "appearance": 0}),
    ("A1-A7 (headings)", {"appearance": 0}),
    ("A1-A6 + appearance hard", {"a7": 0, "appearance": 1}),
    ("A1-A6 + appearance soft", {"a7": 0, "appearance": 2}),
    ("A1-A7 + appearance hard", {"appearance": 1}),
    ("A1-A7 + appearance soft", {"appearance": 2}),
)


def analyse(obs: Observations, consts: dict[str, int], cap: int) -> dict:
    """Candidate maps (capped), every optimal map (capped) and its cost."""
    def control() -> clingo.Control:
        ctl = make_control(consts)
        load_program(ctl, online=False, extra=SHOW)
        ctl.add("base", [], obs.to_text())
        ctl.ground([("base", [])])
        return ctl

    decoder = Decoder()
    decoder.add(obs)
    ctl = control()
    ctl.configuration.solve.opt_mode = "optN"
    ctl.configuration.solve.models = 0
    optimal, cost, capped_opt = [], (), False
    with ctl.solve(yield_=True) as handle:
        for model in handle:
            if model.optimality_proven:
                optimal.append(decoder.decode(model.symbols(shown=True)))
                cost = tuple(model.cost)
                if len(optimal) >= cap:
                    capped_opt = True
                    break
    candidates, capped = count_models(control(), cap)
    return {"candidates": candidates, "capped": capped, "optimal": optimal,
            "optimal_capped": capped_opt, "cost": cost}


def table(title: str, obs: Observations, run: Run, cap: int) -> None:
    """One table: a row per setting."""
    truth = run.true_place_names()
    acc = fact_accuracy(obs, run.place_of)
    print(f"\n{title}")
    print(f"  {len(run.place_of)} visits; facts: looks_same {len(obs.looks_same)} "
          f"({acc['same_wrong']} of different true places), looks_different "
          f"{len(obs.looks_different)} ({acc['different_wrong']} of one true place)")
    print(f"  {'setting':32s} {'candidates':>10s} {'optimal':>8s} {'places':>6s} {'paths':>5s} "
          f"{'true map optimal':>16s} {'preferred = true':>16s}  cost    ms")
    for label, consts in SETTINGS:
        t0 = time.perf_counter()
        a = analyse(obs, consts, cap)
        ms = 1000 * (time.perf_counter() - t0)
        opt = a["optimal"]
        cand = f"{a['candidates']}{'+' if a['capped'] else ''}"
        nopt = f"{len(opt)}{'+' if a['optimal_capped'] else ''}"
        if not opt:
            print(f"  {label:32s} {cand:>10s} {nopt:>8s}  no map")
            continue
        first = opt[0]
        true_opt = sum(1 for m in opt if m.place_of == truth)
        pref = "yes" if len(opt) == 1 and first.place_of == truth else ("no" if true_opt == 0 else "ambiguous")
        print(f"  {label:32s} {cand:>10s} {nopt:>8s} {first.num_places:>6d} {first.num_classes:>5d} "
              f"{('yes' if true_opt else 'no'):>16s} {pref:>16s}  {str(a['cost']):9s} {ms:5.0f}")


def main(argv: Sequence[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--seed", type=int, default=0, help="camera and position-noise seed")
    ap.add_argument("--noise-xy", type=float, default=0.1, help="camera position noise, m per axis")
    ap.add_argument("--cap", type=int, default=100_000, help="count cap (candidate and optimal maps)")
    ap.add_argument("--quick", action="store_true", help="tables 1 and 2 only, one two-robot case")
    args = ap.parse_args(argv)
    graph, sim = aces_grid(), load("aces")
    mapping = aces_place_map(sim)
    print("ACES: graph place 3*row+col -> simulator place:", mapping)
    print(f"camera: 720x120 panoramas, position noise {args.noise_xy} m per axis, seed {args.seed}; "
          "facts for every pair of visits with equal star size, threshold 0.60")

    ex = next(e for e in examples() if e.name == "aces_route")
    obs, _ = run_appearance(ex.run, graph, sim, mapping, noise_xy=args.noise_xy, seed=args.seed)
    table("1. one robot, aces_route (" + " ".join(map(str, ACES_ROUTE)) + "), perfect odometry",
          obs, ex.run, args.cap)

    second = [(7, 4, 1, 0, 3, 6, 7)] if args.quick else [(7, 4, 1, 0, 3, 6, 7), (5, 4, 3),
                                                           (7, 4, 1, 0, 1, 2, 5, 4, 3, 0, 3, 6, 7, 8, 5)]
    for route_b in second:
        run = simulate(graph, [ACES_ROUTE, route_b], frames_deg=[0.0, 137.0], schedule="round_robin",
                       seed=args.seed)
        obs, _ = run_appearance(run, graph, sim, mapping, noise_xy=args.noise_xy, seed=args.seed)
        table("2. two robots, frames 0 and 137 deg, round robin: A = aces_route, B = "
              + " ".join(map(str, route_b)) + " (odometry noise: graphworld defaults)",
              obs, run, args.cap)

    if args.quick:
        return 0
    print("\n3. facts against the truth by camera position noise, and the A1-A7 preferred map, hard / soft"
          " (one robot: aces_route; two robots: B = 7 4 1 0 3 6 7 as in table 2)")
    print(f"  {'noise m':>7s} {'robots':>6s} {'same ok':>7s} {'same wrong':>10s} {'diff ok':>7s} "
          f"{'diff wrong':>10s}  {'hard: optimal, = true':>22s} {'soft: optimal, = true':>22s}")
    two = simulate(graph, [ACES_ROUTE, (7, 4, 1, 0, 3, 6, 7)], frames_deg=[0.0, 137.0],
                   schedule="round_robin", seed=args.seed)
    for noise in (0.0, 0.1, 0.3, 0.5, 1.0):
        for robots, run in ((1, ex.run), (2, two)):
            obs, _ = run_appearance(run, graph, sim, mapping, noise_xy=noise, seed=args.seed)
            acc = fact_accuracy(obs, run.place_of)
            verdict = []
            for mode in (1, 2):
                opt = analyse(obs, {"appearance": mode}, 100)["optimal"]
                if not opt:
                    verdict.append("no map")
                    continue
                ok = len(opt) == 1 and opt[0].place_of == run.true_place_names()
                verdict.append(f"{len(opt)}, {'yes' if ok else 'no'} ({opt[0].num_places} places)")
            print(f"  {noise:7.1f} {robots:6d} {acc['same_right']:7d} {acc['same_wrong']:10d} "
                  f"{acc['different_right']:7d} {acc['different_wrong']:10d}  {verdict[0]:>22s} {verdict[1]:>22s}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
