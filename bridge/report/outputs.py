"""The outputs of an online run, as SPEC section 5 promises them in the output
folder: facts.lp, map.json, the map pictures, and the exports next to
map.json (map.tmap2.yaml, map.graphml, the viewer index.html). One writer for
explore, replay and team runs."""
from __future__ import annotations

import os
from typing import Callable

from bridge.abduce.online import OnlineRun
from bridge.report.exports import PageExtras, write_exports
from bridge.report.layout import Layout, relax
from bridge.report.mapjson import map_json, write_map_json
from bridge.report.pictures import draw_counts, draw_map
from bridge.report.summary import summary_line
from bridge.report.truth import TruthCounts


def write_outputs(run: OnlineRun, folder: str, *, truth: TruthCounts | None = None,
                  title: str = "", centres: dict[int, tuple[float, float]] | None = None,
                  pictures: Callable[[Layout], PageExtras | None] | None = None) -> dict:
    """facts.lp, map.json, map.png, counts.png and the exports in ``folder``;
    returns map.json. ``centres``: each visit's measured place centre (its
    trace's frame), to put the layout in that frame; ``pictures``: the run's
    own pictures, drawn before the viewer page that embeds them."""
    os.makedirs(folder, exist_ok=True)
    with open(os.path.join(folder, "facts.lp"), "w", encoding="utf-8") as handle:
        handle.write(run.obs.to_text())
    result = run.result
    if result is None or result.map is None:
        raise ValueError("no map to write: no visit was explained")
    data = map_json(result, visits=len(run.obs.visits()), travels=len(run.obs.travels),
                    truth=truth)
    write_map_json(os.path.join(folder, "map.json"), data)
    layout = relax(result.map, run.obs, centres)
    draw_map(result.map, layout, os.path.join(folder, "map.png"), title=title)
    counts_after_travel = run.counts[1:] if len(run.counts) > 1 else run.counts
    capped_after_travel = run.capped[1:] if len(run.capped) > 1 else run.capped
    draw_counts({"local topology (LPM)": counts_after_travel},
                os.path.join(folder, "counts.png"),
                capped={"local topology (LPM)": capped_after_travel})
    extras = pictures(layout) if pictures else None
    write_exports(folder, data, layout.positions, counts=counts_after_travel, capped=capped_after_travel,
                  title=title, summary=summary_line(data), extras=extras)
    return data
