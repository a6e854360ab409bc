"""Maps out of the abducer, for people and for tools: readable text and map.json.

map.json follows SPEC section 6 exactly; :func:`map_json` is the one place
that writes it, so explore, replay and solve agree.
"""
from __future__ import annotations

import json
from typing import Any, NamedTuple

from bridge.abducer import Result, TopoMap


class TruthCounts(NamedTuple):
    """Ground-truth size of a world's explored part, to score a map against."""

    num_places: int
    num_paths: int
    num_segments: int


def describe_map(topo: TopoMap) -> str:
    """A few lines a person can check: places with visits and stars, paths in
    order, segments."""
    lines = [f"{topo.num_places} places, {topo.num_paths} paths, {topo.num_segments} segments"]
    for p in topo.places:
        visits = ", ".join(str(v) for v in topo.visits_of(p))
        rot = ", ".join(f"{v}:{topo.rotation[v]}" for v in topo.visits_of(p) if v != p)
        star = " ".join(topo.stars[p])
        lines.append(f"  place {p}: visits {visits}" + (f" (rotations {rot})" if rot else "")
                     + f"; star [{star}]")
    for path in topo.paths:
        if path.travelled:
            lines.append(f"  path {path.id}: " + " - ".join(str(p) for p in path.places))
    for s in topo.undirected_segments():
        lines.append(f"  segment ({s.place},{s.dstate}) -> ({s.to_place},{s.to_dstate})")
    return "\n".join(lines)


def summary_line(data: dict[str, Any], verdict: str = "") -> str:
    """One line on a map.json dictionary: sizes, ``verdict`` (e.g. against the
    truth), uniqueness and the candidate count (``+`` when the cap was hit)."""
    count = data["candidates"]
    more = "+" if data.get("candidates_capped") else ""
    return (f"preferred map: {data['num_places']} places, {data['num_paths']} paths, "
            f"{data['num_segments']} segments{verdict}; "
            + ("unique" if data["unique"] else "NOT unique: other maps are as simple")
            + f"; {count}{more} candidate maps")


def map_json(result: Result, *, visits: int, travels: int,
             truth: TruthCounts | None = None) -> dict[str, Any]:
    """The SPEC section 6 dictionary for a solved result."""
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
        "truth": None,
    }
    if truth is not None:
        out["truth"] = {"num_places": truth.num_places, "num_paths": truth.num_paths,
                        "num_segments": truth.num_segments,
                        "correct": (topo.num_places, topo.num_paths, topo.num_segments)
                        == tuple(truth)}
    return out


def write_map_json(path: str, data: dict[str, Any]) -> None:
    """Write map.json deterministically (sorted keys are not used: SPEC order)."""
    with open(path, "w", encoding="utf-8") as handle:
        json.dump(data, handle, indent=1)
        handle.write("\n")
