"""Why an exploration made more places than the world has: explore a world
(one robot, LPM mode, robot seed 0, the landed noise, as bench_heldout) and
print visit by visit the map's place, the true place, the star read there
(laws and odometry headings), the odometry centre and the true position,
marking the visits that came back to a true place already seen and were
put at a new map place (a missed revisit).

``PYTHONPATH=. .venv/bin/python benchmarks/diag_revisits.py WORLD [--max-travels N] [--positions on|off] [--cycles on|off] [--out DIR]``

Writes ``DIR/visits.json`` (the table, for later reading without a re-run)
and ``DIR/explore.log`` (the explorer's visit-by-visit status). Develop
worlds only: looking at a held-out world's visits would tune on it.
"""
from __future__ import annotations

import argparse
import json
import math
import os
import sys

from bridge.agents import cycles, positions
from bridge.agents.explore import explore_world
from bridge.report.truth import truth_counts, truth_score, visit_true_places
from sim.worlds import load


def visit_rows(run, world) -> list[dict]:
    """One dictionary per visit: map place, true place, star, positions, the arriving travel."""
    topo = run.results[-1].map
    true_of = visit_true_places(world, [v.true_xy for v in run.visits])
    travels = {t.to_visit: t for t in run.obs.travels}
    lengths = {x.visit: x.cm for x in run.obs.lengths}
    rows = []
    for rec, true_place in zip(run.visits, true_of):
        t = travels.get(rec.visit)
        rows.append({"visit": rec.visit, "place": topo.place_of.get(rec.visit), "true": true_place,
                     "laws": [d.law for d in rec.star.dstates],
                     "headings": [round(math.degrees(d.heading_rad)) for d in rec.star.dstates],
                     "center": [round(c, 2) for c in rec.center],
                     "true_xy": [round(c, 2) for c in rec.true_xy],
                     "from": None if t is None else [t.visit, t.dstate, t.arrival],
                     "cm": None if t is None else lengths.get(t.visit)})
    return rows


def mark_missed(rows: list[dict]) -> None:
    """``missed``: the true place was seen before and every earlier visit of
    it is at another map place (the map made it a new place)."""
    seen: dict[int, set] = {}
    for r in rows:
        earlier = seen.setdefault(r["true"], set()) if r["true"] is not None else None
        r["missed"] = bool(earlier) and r["place"] not in earlier
        if earlier is not None:
            earlier.add(r["place"])


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("world")
    ap.add_argument("--max-travels", type=int, default=150)
    ap.add_argument("--out", default="out/diag")
    ap.add_argument("--positions", choices=("on", "off"), default=None,
                    help="visit positions and P1 (bridge.agents.positions.POSITIONS; default: its default)")
    ap.add_argument("--cycles", choices=("on", "off"), default=None,
                    help="refute merges that leave a short cycle open (bridge.agents.cycles.CHECK_CYCLES)")
    args = ap.parse_args(argv)
    if args.cycles is not None:
        cycles.CHECK_CYCLES = args.cycles == "on"
    if args.positions is not None:
        positions.POSITIONS = args.positions == "on"
    os.makedirs(args.out, exist_ok=True)
    world = load(args.world)
    with open(os.path.join(args.out, "explore.log"), "w") as log:
        run = explore_world(world, seed=0, max_travels=args.max_travels, count=False, cap=1000, out=log)
    topo = run.results[-1].map
    rows = visit_rows(run, world)
    mark_missed(rows)
    score = truth_score(topo, truth_counts(world), [r["true"] for r in rows])
    summary = {"world": args.world, "places": topo.num_places, "true_places": score["num_places"],
               "correct": score["correct"], "unique": run.results[-1].unique, "splits": run.cuts,
               "stopped": run.stopped, "visits": len(rows)}
    with open(os.path.join(args.out, "visits.json"), "w") as f:
        json.dump({"summary": summary, "visits": rows}, f, indent=0)
    print(json.dumps(summary))
    for r in rows:
        flag = "MISSED" if r["missed"] else ""
        print(f"{r['visit']:4d} place {r['place']!s:>4} true {r['true']!s:>4} {flag:6s} from {r['from']} "
              f"{r['cm']} cm  {list(zip(r['laws'], r['headings']))} at {r['center']} true {r['true_xy']}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
