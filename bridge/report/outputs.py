"""The outputs of an online run, as SPEC section 5 promises them in the output
folder: facts.lp, map.json and the map pictures. One writer for explore,
replay and team runs."""
from __future__ import annotations

import os
from typing import Sequence

from bridge.abduce.online import OnlineRun
from bridge.report.layout import relax
from bridge.report.mapjson import map_json, write_map_json
from bridge.report.pictures import draw_counts, draw_map
from bridge.report.truth import TruthCounts


def write_outputs(run: OnlineRun, folder: str, *, truth: TruthCounts | None = None,
                  title: str = "", place_of_visit: Sequence[int | None] | None = None) -> dict:
    """facts.lp, map.json, map.png and counts.png in ``folder``; returns map.json.
    ``place_of_visit``: the true place of each visit, for map.json's truth."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "facts.lp"), "w", encoding="utf-8") as handle:
        handle.write(run.obs.to_text())
    result = run.result
    if result is None or result.map is None:
        raise ValueError("no map to write: no visit was explained")
    data = map_json(result, visits=len(run.obs.visits()), travels=len(run.obs.travels),
                    truth=truth, place_of_visit=place_of_visit, trace_splits=run.cuts)
    write_map_json(os.path.join(folder, "map.json"), data)
    layout = relax(result.map, run.obs)
    draw_map(result.map, layout, os.path.join(folder, "map.png"), title=title)
    counts_after_travel = run.counts[1:] if len(run.counts) > 1 else run.counts
    draw_counts({"local topology (LPM)": counts_after_travel},
                os.path.join(folder, "counts.png"),
                capped={"local topology (LPM)": run.capped[1:]})
    return data
