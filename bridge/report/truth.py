"""Scoring a map against ground truth (SPEC section 6 ``truth``).

One copy of the rule for every mode (one robot, teams, views): a map is the
true map only when it groups the visits exactly as the true places do (the
same partition of visits; a visit at no true place breaks it) and has the
true numbers of places, paths and segments. Equal counts with visits grouped
wrongly are not correct.
"""
from __future__ import annotations

from typing import Any, NamedTuple, Sequence

from bridge.abduce.topomap import TopoMap

#: Metres: a visit whose true pose lies within this of a true place centre is
#: at that place (the nearest); beyond it, at no true place.
VISIT_RADIUS_M = 2.0


class TruthCounts(NamedTuple):
    """Ground-truth size of a world's explored part, to score a map against
    (num_paths None: the truth does not know it; not compared then)."""

    num_places: int
    num_paths: int | None
    num_segments: int


def same_grouping(map_place_of: Sequence[object], true_place_of: Sequence[int | None]) -> bool:
    """Whether two labellings of the visits group them alike: visits share a
    map place exactly when they share a true place (None, no true place,
    shares with nothing and breaks the grouping)."""
    if None in true_place_of or len(map_place_of) != len(true_place_of):
        return False
    forward: dict[object, int] = {}
    backward: dict[int, object] = {}
    for m, t in zip(map_place_of, true_place_of):
        if forward.setdefault(m, t) != t or backward.setdefault(t, m) != m:  # type: ignore[arg-type]
            return False
    return True


def partition_is_true(topo: TopoMap, true_place_of: list[int | None]) -> bool:
    """Every visit's map place groups the visits as their true places do."""
    return same_grouping([topo.place_of.get(v) for v in range(len(true_place_of))], true_place_of)


def truth_counts(world) -> TruthCounts | None:
    """The three counts of a simulated world's ground truth (None without one)."""
    if world.truth is None:
        return None
    t = world.truth
    return TruthCounts(len(t.places), t.num_paths(), t.num_segments())


def visit_true_places(world, true_xy: Sequence[tuple[float, float]]) -> list[int | None]:
    """The true place of each visit from its true position (scoring only)."""
    return [world.truth.place_at(x, y, radius=VISIT_RADIUS_M) for x, y in true_xy]


def truth_entry(counts: tuple[int, int, int], grouped_right: bool, truth: TruthCounts,
                place_of_visit: Sequence[int | None] | None) -> dict[str, Any]:
    """map.json's ``truth``: the true counts, the true place of every visit
    (``None`` entries when unknown), and ``correct``."""
    return {"num_places": truth.num_places, "num_paths": truth.num_paths,
            "num_segments": truth.num_segments,
            "place_of_visit": None if place_of_visit is None else list(place_of_visit),
            "correct": bool(grouped_right) and all(t is None or s == t for s, t in zip(counts, truth))}


def truth_score(topo: TopoMap, truth: TruthCounts, place_of_visit: Sequence[int | None] | None) -> dict[str, Any]:
    """:func:`truth_entry` for an LPM-mode map (grouping by :func:`partition_is_true`)."""
    grouped = place_of_visit is not None and partition_is_true(topo, list(place_of_visit))
    return truth_entry((topo.num_places, topo.num_paths, topo.num_segments), grouped, truth, place_of_visit)


def truth_verdict(truth: dict[str, Any] | None, counts: tuple[int, int, int]) -> str:
    """The summary line's words on map.json's ``truth``: "= the true map" only
    when it is correct; otherwise the true counts, and why equal counts are
    still wrong."""
    if truth is None:
        return ""
    if truth["correct"]:
        return " = the true map"
    sizes = tuple(counts) == (truth["num_places"], truth["num_paths"], truth["num_segments"])
    return (f" (truth: {truth['num_places']} places, {truth['num_paths']} paths, "
            f"{truth['num_segments']} segments"
            + ("; sizes agree but visits are grouped wrongly: not the true map" if sizes else "") + ")")
