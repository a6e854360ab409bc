"""``python -m bridge replay LOG --out DIR``: the exploration pipeline over a
recorded CARMEN laser log instead of the simulator.

perception segments the run into visits (place neighbourhoods, each with the
star read off an LPM of the scans gathered there) and travels (the dstate
left along, the one arrived on, the odometric length); this module writes
those as SPEC facts, abduces the map online, and writes the same outputs as
``explore`` (no ground truth: map.json's ``truth`` is null). A travel the
segmentation could not tie to a dstate at either end cannot be a fact: the
visit after it starts a new trace, and the replay says so.
"""
from __future__ import annotations

import argparse
import os
import sys
import time

from bridge.schema import TRAVEL_LAWS, Observations, Travel, TravelLength


def segmentation_facts(seg) -> tuple[Observations, list[str]]:
    """SPEC facts of a perception Segmentation, and notes on what was dropped."""
    from bridge.explore import star_facts
    obs = Observations()
    notes: list[str] = []
    for v, visit in enumerate(seg.visits):
        obs.extend(star_facts(v, visit.star))
    for t in seg.travels:
        a, b = seg.visits[t.from_visit].star.dstates, seg.visits[t.to_visit].star.dstates
        ok = (t.leave_dstate is not None and t.arrive_dstate is not None
              and a[t.leave_dstate].law in TRAVEL_LAWS
              and b[b[t.arrive_dstate].reverse_index].law in TRAVEL_LAWS)
        if not ok:
            notes.append(f"travel {t.from_visit}->{t.to_visit} not tied to travelable dstates: "
                         f"visit {t.to_visit} starts a new trace")
            continue
        obs.travels.append(Travel(t.from_visit, t.leave_dstate, t.to_visit, t.arrive_dstate))
        obs.lengths.append(TravelLength(t.from_visit, max(1, int(round(t.length_m * 100)))))
    return obs, notes


def run_replay(args: argparse.Namespace) -> int:
    from bridge.online import abduce_online, write_outputs
    from bridge.report import summary_line
    from bridge.validate import describe_errors, validate
    from perception.carmen import CarmenFormatError, read_laser
    from perception.segment import segment_run
    start = time.perf_counter()
    try:
        records = read_laser(args.log)
    except (OSError, CarmenFormatError, ValueError) as exc:
        print(f"input error: {args.log}: {exc}", file=sys.stderr)
        return 2
    if not records:
        print(f"input error: {args.log}: no FLASER/ROBOTLASER1 lines", file=sys.stderr)
        return 2
    print(f"{args.log}: {len(records)} scans; segmenting into visits and travels ...", flush=True)
    seg = segment_run(records)
    obs, notes = segmentation_facts(seg)
    for note in notes:
        print("note: " + note)
    errors = validate(obs)
    if errors:
        print("perception produced facts that break SPEC section 1:\n" + describe_errors(errors),
              file=sys.stderr)
        return 2
    print(f"{len(seg.visits)} visits, {len(obs.travels)} travels "
          f"({time.perf_counter() - start:.1f} s); abducing online:")
    if not seg.visits:
        print("no place neighbourhood found in the log: no map", file=sys.stderr)
        return 1
    run = abduce_online([obs.for_visit(v) for v in obs.visits()], cap=args.count_cap)
    data = write_outputs(run, args.out, truth=None,
                         title=f"{os.path.basename(args.log)}: preferred map, relaxed layout")
    _draw_run(records, seg, run, args.out)
    print(f"{summary_line(data)} ({time.perf_counter() - start:.1f} s)")
    print(f"wrote {args.out}/: facts.lp map.json map.png counts.png run.png")
    return 0


def _draw_run(records, seg, run, folder: str) -> None:
    """run.png: the log's scans as a map, with the visits' place centres."""
    from perception.runmap import build_run_map, draw_run_map
    grid = build_run_map(records)
    places = [v.core_xy for v in seg.visits]
    draw_run_map(grid, records, os.path.join(folder, "run.png"), places=places,
                 title=f"{len(seg.visits)} visits")


def register(sub) -> None:
    p = sub.add_parser("replay", help="the pipeline over a recorded CARMEN log")
    p.add_argument("log", help="CARMEN log (.log, .clf, optionally .gz)")
    p.add_argument("--out", required=True, help="output folder")
    p.add_argument("--count-cap", type=int, default=100_000)
    p.set_defaults(run=run_replay)
