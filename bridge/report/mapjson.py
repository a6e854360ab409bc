"""map.json (SPEC section 6): :func:`map_json` is the one place that builds
it, so explore, replay and solve agree."""
from __future__ import annotations

import json
from typing import Any, Sequence

from bridge.abduce.topomap import Result
from bridge.report.truth import TruthCounts, truth_score


def map_json(result: Result, *, visits: int, travels: int,
             truth: TruthCounts | None = None,
             visit_poses: list[tuple[float, float, float]] | None = None,
             place_of_visit: list[int | None] | None = None,
             trace_splits: Sequence[int] = ()) -> dict[str, Any]:
    """The SPEC section 6 dictionary for a solved result. ``visit_poses`` (m, m, rad)
    fills ``visit_poses``; ``place_of_visit`` (each visit's true place) fills
    ``truth.place_of_visit`` and makes ``truth.correct`` also require the true
    partition of the visits (a ``truth.num_paths`` of None is not
    compared); without it ``correct`` is false: SPEC
    section 6 wants the partition, and unknown visits cannot be grouped.
    ``trace_splits``: the visits where the trace was split (extension key,
    docs/SPEC-extensions.md)."""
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
    }
    if visit_poses is not None:
        out["visit_poses"] = [[round(float(x), 3), round(float(y), 3), round(float(th), 4)]
                              for x, y, th in visit_poses]
    if result.limited:      # SPEC-extensions E15: the solve stopped at the conflict limit
        out["solve_limited"] = True
    out["misperceived"] = [m.to_json() for m in topo.misperceived]   # SPEC section 7
    out["trace_splits"] = list(trace_splits)
    out["truth"] = None
    if truth is not None:
        out["truth"] = truth_score(topo, truth, place_of_visit)
    return out


def write_map_json(path: str, data: dict[str, Any]) -> None:
    """Write map.json deterministically (sorted keys are not used: SPEC order)."""
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(data, handle, indent=1)
        handle.write("\n")
