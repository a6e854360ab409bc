"""Log replay: the exploration pipeline over a recorded CARMEN laser log
instead of the simulator (the command line is :mod:`bridge.cli.replay`).

perception segments the run into visits (place neighbourhoods, each with the
star read off an LPM of the scans gathered there) and travels (the dstate
left along, the one arrived on, the odometric length); this module writes
those as SPEC facts, abduces the map online, and writes the same outputs as
``explore`` (no ground truth: map.json's ``truth`` is null). A travel the
segmentation could not tie to a dstate at either end cannot be a fact: the
visit after it starts a new trace, and the replay says so.
"""
from __future__ import annotations

import os

from bridge.facts.schema import TRAVEL_LAWS, Observations, Travel, TravelLength
from bridge.facts.visit import length_cm, star_facts
from perception.runmap import build_run_map, draw_run_map


def segmentation_facts(seg) -> tuple[Observations, list[str]]:
    """SPEC facts of a perception Segmentation, and notes on what was dropped."""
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
        obs.lengths.append(TravelLength(t.from_visit, length_cm(t.length_m)))
    return obs, notes


def draw_run(records, seg, run, folder: str) -> None:
    """run.png: the log's scans as a map, with the visits' place centres."""
    grid = build_run_map(records)
    places = [v.core_xy for v in seg.visits]
    draw_run_map(grid, records, os.path.join(folder, "run.png"), places=places,
                 title=f"{len(seg.visits)} visits")
