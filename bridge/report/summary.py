"""Maps out of the abducer, for people: a readable description and the one
summary line of explore, replay and team runs."""
from __future__ import annotations

from typing import Any

from bridge.abduce.topomap import TopoMap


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
    lines += misperceived_lines(topo)
    return "\n".join(lines)


def misperceived_lines(topo: TopoMap) -> list[str]:
    """One line per observation the map judges wrong (SPEC section 7)."""
    return [f"  misperceived: {m.describe()}  [{m.atom()}]" for m in topo.misperceived]


def summary_line(data: dict[str, Any], verdict: str = "") -> str:
    """One line on a map.json dictionary: sizes, ``verdict`` (e.g. against the
    truth), uniqueness (or that the solve stopped at the conflict limit,
    SPEC-extensions E15) and the candidate count (``+`` when the cap was hit),
    after ``INTERRUPTED (why):`` when a signal stopped the run early."""
    count = data["candidates"]
    more = "+" if data.get("candidates_capped") else ""
    stopped = f"INTERRUPTED ({data['interrupted']}): " if data.get("interrupted") else ""
    return (f"{stopped}preferred map: {data['num_places']} places, {data['num_paths']} paths, "
            f"{data['num_segments']} segments{verdict}; "
            + ("NOT proven: the solve stopped at the conflict limit" if data.get("solve_limited") else
               "unique" if data["unique"] else "NOT unique: other maps are as simple")
            + ("; candidate maps not counted" if count is None else
               f"; {count}{more} candidate map{'' if count == 1 and not more else 's'}"))
