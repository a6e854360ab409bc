"""Why an exploration made more places than the world has: explore a world
(one robot, LPM mode, robot seed 0, the landed noise, as bench_heldout) and
print visit by visit the map's place, the true place, the star read there
(laws and odometry headings), the odometry centre and the true position,
marking the visits that came back to a true place already seen and were
put at a new map place (a missed revisit).

``PYTHONPATH=. .venv/bin/python benchmarks/diag_revisits.py WORLD [--max-travels N] [--positions on|off] [--cycles on|off] [--reread on|off] [--out DIR]``
or ``... diag_revisits.py --stored DIR/visits.json ...`` (explore nothing: each stored run's
summary and the closure of its final map's short cycles, worst first)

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


def cycle_fit(rows: list[dict]) -> list[tuple]:
    """The final map's short cycles (bridge.agents.cycles, every one, not only
    the open ones), worst first: (places, length m, closure error m, (error -
    CLOSE_ABS_M) / length); a cycle is open when the last exceeds CLOSE_REL."""
    place_of = {r["visit"]: r["place"] for r in rows if r["place"] is not None}
    travels = [(r["from"][0], r["visit"]) for r in rows if r["from"]]
    centres = {r["visit"]: tuple(r["center"]) for r in rows}
    found = cycles.short_cycles(place_of, travels, centres)
    ratio = [(c.places, round(c.length_m, 1), round(c.error_m, 1),
              round((c.error_m - cycles.CLOSE_ABS_M) / c.length_m, 2)) for c in found]
    return sorted(ratio, key=lambda c: -c[3])


def print_stored(paths: list[str]) -> int:
    """For stored visits.json files: the run's summary and its worst short cycles."""
    for path in paths:
        with open(path) as f:
            data = json.load(f)
        s = data["summary"]
        print(f"{s['world']}: {s['places']} places for {s['true_places']}, true map {s['correct']}, "
              f"unique {s['unique']}; worst cycles {cycle_fit(data['visits'])[:2]}")
    return 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("world", nargs="?")
    ap.add_argument("--stored", nargs="+", metavar="VISITS_JSON",
                    help="explore nothing: the summary and worst short cycles of stored runs")
    ap.add_argument("--max-travels", type=int, default=150)
    ap.add_argument("--out", default="out/diag")
    ap.add_argument("--positions", choices=("on", "off"), default=None,
                    help="visit positions and P1 (bridge.agents.positions.POSITIONS; default: its default)")
    ap.add_argument("--cycles", choices=("on", "off"), default=None,
                    help="refute merges that leave a short cycle open (bridge.agents.cycles.REFUTE_MERGES)")
    ap.add_argument("--reread", choices=("on", "off"), default=None,
                    help="re-read one law before a trace split (bridge.agents.explore.REREAD, kind M1o)")
    args = ap.parse_args(argv)
    if args.stored:
        return print_stored(args.stored)
    if args.world is None:
        ap.error("a world (or --stored)")
    if args.cycles is not None:
        cycles.REFUTE_MERGES = args.cycles == "on"
    if args.positions is not None:
        positions.POSITIONS = args.positions == "on"
    os.makedirs(args.out, exist_ok=True)
    world = load(args.world)
    with open(os.path.join(args.out, "explore.log"), "w") as log:
        run = explore_world(world, seed=0, max_travels=args.max_travels, count=False, cap=1000, out=log,
                            reread=None if args.reread is None else args.reread == "on")
    topo = run.results[-1].map
    rows = visit_rows(run, world)
    mark_missed(rows)
    score = truth_score(topo, truth_counts(world), [r["true"] for r in rows])
    summary = {"world": args.world, "places": topo.num_places, "true_places": score["num_places"],
               "correct": score["correct"], "unique": run.results[-1].unique, "splits": run.cuts,
               "stopped": run.stopped, "visits": len(rows),
               "misperceived": [m.atom() for m in topo.misperceived]}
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
