"""Where does the map first go wrong? Explore a develop world (one robot, LPM
mode, robot seed 0, the landed noise, as bench_heldout) and, after every
visit, compare the preferred map's grouping of the visits so far with the
true places: a *false merge* (one map place holding visits of two true
places) or a *missed revisit* (one true place split over two map places).
Prints one line per visit where the verdict changes and the first wrong
visit with its kind, and stores every visit's grouping.

``PYTHONPATH=. .venv/bin/python benchmarks/diag_first_wrong.py WORLD [--max-travels N] [--out DIR]``
or ``... diag_first_wrong.py --stored DIR/first_wrong.json`` (explore nothing).

Writes ``DIR/first_wrong.json`` and ``DIR/explore.log``. Develop worlds
only: looking at a held-out world's visits would tune on it.
"""
from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Mapping, Sequence

from bridge.agents import cycles
from bridge.agents.explore import explore_world
from bridge.report.truth import visit_true_places
from sim.worlds import load


def grouping_errors(place_of: Mapping[int, int], true_of: Sequence[int | None]) -> dict[str, list]:
    """The false merges (map place -> its true places, when more than one) and
    missed revisits (true place -> its map places, when more than one) of a
    map's grouping of visits 0..len(true_of)-1."""
    by_place: dict[int, set] = {}
    by_true: dict[int, set] = {}
    for v, t in enumerate(true_of):
        p = place_of.get(v)
        if p is None or t is None:
            continue
        by_place.setdefault(p, set()).add(t)
        by_true.setdefault(t, set()).add(p)
    merges = [[p, sorted(ts)] for p, ts in sorted(by_place.items()) if len(ts) > 1]
    splits = [[t, sorted(ps)] for t, ps in sorted(by_true.items()) if len(ps) > 1]
    return {"merges": merges, "splits": splits}


def per_visit(run, true_of: Sequence[int | None]) -> list[dict]:
    """One row per visit: the map's places, unique, and its grouping errors so far."""
    rows = []
    for v, result in enumerate(run.results):
        topo = result.map
        place_of = {} if topo is None else {u: p for u, p in topo.place_of.items() if u <= v}
        err = grouping_errors(place_of, true_of[:v + 1])
        right = [not any(grouping_errors({u: p for u, p in m.place_of.items() if u <= v}, true_of[:v + 1]).values())
                 for m in (result.optimal or [])]
        rows.append({"visit": v, "places": None if topo is None else topo.num_places,
                     "true_seen": len({t for t in true_of[:v + 1] if t is not None}),
                     "unique": result.unique, "optimal": len(result.optimal or []),
                     "place": place_of.get(v), "true": true_of[v],
                     "right_optimal": sum(right), **err})
    return rows


def show(rows: list[dict], out=sys.stdout) -> None:
    """The visits where the grouping's verdict changes, and the first wrong one."""
    last = None
    first = next((r for r in rows if r["merges"] or r["splits"]), None)
    for r in rows:
        verdict = (json.dumps(r["merges"]), len(r["splits"]))
        if verdict != last:
            print(f"visit {r['visit']:3d}: place {r['place']} true {r['true']}, {r['places']} places for "
                  f"{r['true_seen']} seen, unique {r['unique']} ({r['optimal']} optimal, "
                  f"{r['right_optimal']} right); "
                  f"merges {r['merges']} splits {r['splits']}", file=out)
            last = verdict
    if first is None:
        print("the grouping is right after every visit", file=out)
    else:
        kind = "false merge" if first["merges"] else "missed revisit"
        print(f"FIRST WRONG at visit {first['visit']}: {kind}", file=out)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("world", nargs="?")
    ap.add_argument("--stored", metavar="JSON")
    ap.add_argument("--max-travels", type=int, default=150)
    ap.add_argument("--out", default="out/first_wrong")
    ap.add_argument("--refute", choices=("off", "latest", "closing"), default=None,
                    help="refute merges that leave a short cycle open (bridge.agents.cycles.REFUTE_MERGES, "
                         "REFUTE_MODE; default: the defaults)")
    ap.add_argument("--reread", choices=("on", "off"), default=None,
                    help="re-read one law before a trace split (bridge.agents.explore.REREAD, M1o; "
                         "default: the default)")
    args = ap.parse_args(argv)
    if args.stored:
        with open(args.stored) as f:
            data = json.load(f)
        print(json.dumps(data["summary"]))
        show(data["rows"])
        return 0
    if args.world is None:
        ap.error("a world (or --stored)")
    if args.refute is not None:
        cycles.REFUTE_MERGES = args.refute != "off"
        cycles.REFUTE_MODE = args.refute if args.refute != "off" else cycles.REFUTE_MODE
    os.makedirs(args.out, exist_ok=True)
    world = load(args.world)
    with open(os.path.join(args.out, "explore.log"), "w") as log:
        reread = None if args.reread is None else args.reread == "on"
        run = explore_world(world, seed=0, max_travels=args.max_travels, count=False, cap=1000, out=log,
                            reread=reread)
    true_of = visit_true_places(world, [r.true_xy for r in run.visits])
    rows = per_visit(run, true_of)
    summary = {"world": args.world, "visits": len(run.visits), "stopped": run.stopped, "splits": run.cuts,
               "refute": cycles.REFUTE_MODE if cycles.REFUTE_MERGES else "off"}
    with open(os.path.join(args.out, "first_wrong.json"), "w") as f:
        json.dump({"summary": summary, "rows": rows,
                   "stars": [[d.law for d in r.star.dstates] for r in run.visits],
                   "centres": [list(r.center) for r in run.visits],
                   "travels": [[t.visit, t.dstate, t.to_visit, t.arrival] for t in run.obs.travels]}, f)
    print(json.dumps(summary))
    show(rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
