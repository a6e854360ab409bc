"""Scoring a map against ground truth (SPEC section 6 ``truth``)."""
from __future__ import annotations

from typing import NamedTuple

from bridge.abduce.topomap import TopoMap


class TruthCounts(NamedTuple):
    """Ground-truth size of a world's explored part, to score a map against."""

    num_places: int
    num_paths: int
    num_segments: int


def partition_is_true(topo: TopoMap, true_place_of: list[int | None]) -> bool:
    """Every visit's map place is the place of the first visit at its true place."""
    if None in true_place_of:
        return False
    first: dict[int, int] = {}
    for v, p in enumerate(true_place_of):
        first.setdefault(p, v)  # type: ignore[arg-type]
    return all(topo.place_of.get(v) == first[p] for v, p in enumerate(true_place_of))  # type: ignore[index]


def truth_counts(world) -> TruthCounts | None:
    """The three counts of a simulated world's ground truth (None without one)."""
    if world.truth is None:
        return None
    t = world.truth
    return TruthCounts(len(t.places), t.num_paths(), t.num_segments())
