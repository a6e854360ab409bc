"""What every export needs from map.json: place names, positions, which path a segment is on."""
from __future__ import annotations

from typing import Any, Mapping


def place_name(place: int) -> str:
    """A place's name in the exports: ``P`` and its id (the place's first visit)."""
    return f"P{place}"


def place_positions(data: Mapping[str, Any],
                    positions: Mapping[int, tuple[float, float]]) -> dict[int, tuple[float, float]]:
    """Every map.json place's position (metres); ValueError naming a place without one."""
    out = {}
    for place in data["places"]:
        p = place["id"]
        if p not in positions:
            raise ValueError(f"place {p} of the map has no position on the layout")
        x, y = positions[p]
        out[p] = (float(x), float(y))
    return out


def segment_path(data: Mapping[str, Any], a: int, b: int) -> list[int] | None:
    """The id [P0, D0] of the path on which places ``a`` and ``b`` are neighbours."""
    for path in data["paths"]:
        seq = path["places"]
        if any({seq[i], seq[i + 1]} == {a, b} for i in range(len(seq) - 1)):
            return list(path["id"])
    return None
