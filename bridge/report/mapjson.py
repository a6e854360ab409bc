"""map.json (SPEC section 6): :func:`map_json` is the one place that builds
it, so explore, replay and solve agree."""
from __future__ import annotations

import json
from typing import Any, Sequence

from bridge.abduce.topomap import Result
from bridge.report.truth import TruthCounts, truth_score


def map_json(result: Result, *, visits: int, travels: int,
             truth: TruthCounts | None = None,
             place_of_visit: Sequence[int | None] | None = None,
             trace_splits: Sequence[int] = ()) -> dict[str, Any]:
    """The SPEC section 6 dictionary for a solved result. ``place_of_visit``:
    the true place of each visit (scoring; without it no map is correct);
    ``trace_splits``: the visits where the trace was split (extension key)."""
    topo = result.map
    if topo is None:
        raise ValueError("no map to write: the observations have no consistent map")
    out: dict[str, Any] = {
        "places": [{"id": p, "visits": topo.visits_of(p), "star": list(topo.stars[p])}
                   for p in topo.places],
        "paths": [{"id": list(path.id), "places": list(path.places)}
                  for path in topo.paths if path.travelled],
        "segments": [list(s) for s in topo.undirected_segments()],
        "num_places": topo.num_places,
        "num_paths": topo.num_paths,
        "num_segments": topo.num_segments,
        "unique": result.unique,
        "candidates": result.candidates,
        "candidates_capped": result.capped,
        "visits": visits,
        "travels": travels,
        "trace_splits": list(trace_splits),
        "truth": None,
    }
    if truth is not None:
        out["truth"] = truth_score(topo, truth, place_of_visit)
    return out


def write_map_json(path: str, data: dict[str, Any]) -> None:
    """Write map.json deterministically (sorted keys are not used: SPEC order)."""
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(data, handle, indent=1)
        handle.write("\n")
