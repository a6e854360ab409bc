"""Topological ground truth of a recorded log, and scoring a map against it.

A truth (``tests/data/truth/<log>.truth.json``, format in docs/log-truth.md)
lists place centres in the log's frame (metres), each with a radius, and the
segments between places. This module reads it, gives each visit its true
place (the nearest place within that place's radius, else None), and scores
a map's grouping of visits into places and its segments:

- place recall: truth places the robot's route entered that some visit is at;
- same-place precision / recall over pairs of visits (the map says "same
  place" for a pair; the truth says so);
- segment precision / recall: a map segment is right when its two places
  stand for two different truth places joined by a truth segment; recall is
  over the truth segments the route drove along;
(whether the map groups the visits exactly as the truth does, SPEC section 6's
partition, is the shared check bridge.report.truth.partition_is_true, not here).

A log whose poses drift (raw odometry) has no places of its own: its truth
names the truth of the corrected log of the same run, and its poses are
carried into that log's frame through scans the two logs share
(``carry_to_reference``). Pure: imports nothing from bridge or sim.
"""
from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Iterable, NamedTuple, Sequence

import networkx as nx
import numpy as np

from perception.angles import wrap_angle
from perception.poses import compose, relative

PLACE_KINDS = ("junction", "turn", "end", "room", "hall")


class TruthFormatError(ValueError):
    """A truth file that cannot be read (the message names the file and what is wrong)."""


class TruthPlace(NamedTuple):
    id: int
    x: float
    y: float
    radius_m: float
    kind: str


class LogTruth(NamedTuple):
    """Places and undirected segments (pairs of place ids, smaller first) of one building.
    ``reference_log``: for a drifting log, the corrected log whose frame the places are in."""

    places: tuple[TruthPlace, ...]
    segments: frozenset[tuple[int, int]]
    log: str = ""
    reference_log: str | None = None


class MapScore(NamedTuple):
    """Scores of one map against a truth; a ratio is None when its denominator is 0."""

    visits: int
    visits_at_no_place: int
    places_visited: int  # truth places the route entered
    place_recall: float | None
    same_precision: float | None
    same_recall: float | None
    segment_precision: float | None
    segment_recall: float | None


def load_truth(path) -> LogTruth:
    """Read a truth file; a drifting log's file is resolved to its reference's places."""
    path = Path(path)
    try:
        data = json.loads(path.read_text())
    except (OSError, ValueError) as exc:
        raise TruthFormatError(f"{path}: cannot read truth ({exc})") from None
    if not isinstance(data, dict):
        raise TruthFormatError(f"{path}: a truth file is a JSON object")
    if "same_building_as" in data:
        ref = load_truth(path.parent / str(data["same_building_as"]))
        return ref._replace(log=str(data.get("log", "")), reference_log=ref.log)
    return _parse_truth(path, data)


def _parse_truth(path: Path, data: dict) -> LogTruth:
    try:
        default_r = float(data.get("radius_m", 1.5))
        places = tuple(TruthPlace(int(p["id"]), float(p["x"]), float(p["y"]),
                                  float(p.get("r", default_r)), str(p.get("kind", "junction")))
                       for p in data["places"])
        segs = [(int(a), int(b)) for a, b in data["segments"]]
    except (KeyError, TypeError, ValueError) as exc:
        raise TruthFormatError(f"{path}: bad place or segment ({exc!r})") from None
    ids = [p.id for p in places]
    if ids != list(range(len(places))):
        raise TruthFormatError(f"{path}: place ids must be 0..{len(places) - 1} in order")
    for p in places:
        if p.radius_m <= 0 or p.kind not in PLACE_KINDS:
            raise TruthFormatError(f"{path}: place {p.id}: radius must be > 0 and kind one of {PLACE_KINDS}")
    for a, b in segs:
        if a == b or not (0 <= a < len(places) and 0 <= b < len(places)):
            raise TruthFormatError(f"{path}: segment [{a}, {b}] must join two different places")
    return LogTruth(places, frozenset((min(a, b), max(a, b)) for a, b in segs), str(data.get("log", "")))


#: Degrees: two segments at one place continue one path when their outward
#: headings are within this of opposite (hand-drawn centres are a little off
#: line; a turn of a corridor, about 90 degrees, ends the path).
STRAIGHT_DEG = 30.0


def path_count(truth: LogTruth, segments: Iterable[tuple[int, int]],
               straight_deg: float = STRAIGHT_DEG) -> int:
    """Paths (SPEC A4, those with a segment) that ``segments`` of the truth form.

    At each place its segments are paired, nearest to straight first, when
    their outward headings are within ``straight_deg`` of opposite; a path is
    a class of segments joined through such pairs.

    >>> t = LogTruth((TruthPlace(0, 0, 0, 1, "end"), TruthPlace(1, 5, 0, 1, "junction"),
    ...               TruthPlace(2, 10, 0, 1, "end"), TruthPlace(3, 5, 5, 1, "end")),
    ...              frozenset({(0, 1), (1, 2), (1, 3)}))
    >>> path_count(t, t.segments)  # a T: the through corridor and its branch
    2
    """
    xy = {p.id: (p.x, p.y) for p in truth.places}
    ends: dict[int, list[tuple[float, tuple[int, int]]]] = {}
    joined = nx.Graph()
    for a, b in sorted({(min(a, b), max(a, b)) for a, b in segments}):
        joined.add_node((a, b))
        for here, there in ((a, b), (b, a)):
            heading = math.atan2(xy[there][1] - xy[here][1], xy[there][0] - xy[here][0])
            ends.setdefault(here, []).append((heading, (a, b)))
    for place_ends in ends.values():
        pairs = sorted((abs(abs(wrap_angle(h1 - h2)) - math.pi), i, j)
                       for i, (h1, _) in enumerate(place_ends)
                       for j, (h2, _) in enumerate(place_ends) if i < j)
        used: set[int] = set()
        for off, i, j in pairs:
            if off <= math.radians(straight_deg) and i not in used and j not in used:
                used |= {i, j}
                joined.add_edge(place_ends[i][1], place_ends[j][1])
    return nx.number_connected_components(joined)


def place_of_visit(truth: LogTruth, poses: Sequence[Sequence[float]]) -> list[int | None]:
    """Each pose's true place: the nearest place within its own radius, else None."""
    out: list[int | None] = []
    for pose in poses:
        best = None
        for p in truth.places:
            d = math.hypot(pose[0] - p.x, pose[1] - p.y)
            if d <= p.radius_m and (best is None or d < best[0]):
                best = (d, p.id)
        out.append(None if best is None else best[1])
    return out


def route_places(truth: LogTruth, trajectory_xy) -> list[int]:
    """The truth places the route enters, in order (a place repeated only after another)."""
    seq: list[int] = []
    for place in place_of_visit(truth, trajectory_xy):
        if place is not None and (not seq or seq[-1] != place):
            seq.append(place)
    return seq


def route_segments(truth: LogTruth, trajectory_xy) -> frozenset[tuple[int, int]]:
    """Truth segments the route drove along: consecutive places it entered, joined by a segment."""
    seq = route_places(truth, trajectory_xy)
    pairs = {(min(a, b), max(a, b)) for a, b in zip(seq, seq[1:])}
    return frozenset(pairs & truth.segments)


def route_passes(truth: LogTruth, trajectory_xy) -> list[tuple[int, int, int]]:
    """Each pass of the route through a truth place: (place, first index, last index) of
    the stretch of poses within the place's radius (a stretch that leaves the radius
    only to come back, at no other place between, is one pass)."""
    passes: list[list[int]] = []
    for i, place in enumerate(place_of_visit(truth, trajectory_xy)):
        if place is None:
            continue
        if passes and passes[-1][0] == place:
            passes[-1][2] = i
        else:
            passes.append([place, i, i])
    return [(p, a, b) for p, a, b in passes]


def pass_recall(passes: Sequence[tuple[int, int, int]], visit_spans: Sequence[tuple[int, int]],
                truth_of: Sequence[int | None]) -> float | None:
    """Share of the route's passes through truth places that perception made a visit of:
    a visit at that true place whose records (first, last) overlap the pass."""
    seen = sum(any(t == place and f <= last and l >= first for (f, l), t in zip(visit_spans, truth_of))
               for place, first, last in passes)
    return _ratio(seen, len(passes))


def _ratio(num: int, den: int) -> float | None:
    return None if den == 0 else num / den


def _pair_counts(truth_of: Sequence[int | None], map_of: Sequence[int | None]) -> tuple[int, int, int]:
    """(pairs the map calls same, pairs the truth calls same, pairs both call same)."""
    n = len(truth_of)
    map_same = truth_same = both = 0
    for i in range(n):
        for j in range(i + 1, n):
            m = map_of[i] is not None and map_of[i] == map_of[j]
            t = truth_of[i] is not None and truth_of[i] == truth_of[j]
            map_same += m
            truth_same += t
            both += m and t
    return map_same, truth_same, both


def map_place_truth(truth_of: Sequence[int | None], map_of: Sequence[int | None]) -> dict[int, int | None]:
    """The truth place each map place stands for: the commonest true place of its visits
    (None when most of its visits are at no true place; a tie goes to a true place, then
    to the smaller id)."""
    votes: dict[int, dict[int | None, int]] = {}
    for t, m in zip(truth_of, map_of):
        if m is not None:
            votes.setdefault(m, {})
            votes[m][t] = votes[m].get(t, 0) + 1
    def rank(item: tuple[int | None, int]) -> tuple[int, bool, int]:
        place, count = item
        return count, place is not None, -(place or 0)
    return {m: max(v.items(), key=rank)[0] for m, v in votes.items()}


def score_map(truth: LogTruth, truth_of: Sequence[int | None], map_of: Sequence[int | None],
              map_segments: Sequence[tuple[int, int]], trajectory_xy) -> MapScore:
    """Score a map: ``truth_of`` / ``map_of`` are each visit's true place and map place;
    ``map_segments`` the map's segments as pairs of map place ids; the trajectory
    (every pose of the log, truth frame) says which truth places and segments the route met."""
    visited = set(route_places(truth, trajectory_xy)) | {t for t in truth_of if t is not None}
    got = {t for t in truth_of if t is not None}
    map_same, truth_same, both = _pair_counts(truth_of, map_of)
    stands = map_place_truth(truth_of, map_of)
    hit: set[tuple[int, int]] = set()
    right = 0
    for p, q in map_segments:
        a, b = stands.get(p), stands.get(q)
        if a is not None and b is not None and a != b and (min(a, b), max(a, b)) in truth.segments:
            right += 1
            hit.add((min(a, b), max(a, b)))
    driven = route_segments(truth, trajectory_xy) | hit
    nulls = sum(t is None for t in truth_of)
    return MapScore(len(truth_of), nulls, len(visited), _ratio(len(got & visited), len(visited)),
                    _ratio(both, map_same), _ratio(both, truth_same),
                    _ratio(right, len(map_segments)), _ratio(len(hit & driven), len(driven)))


def scan_anchors(records, reference_records) -> list[tuple[int, int]]:
    """(index in records, index in reference) of scans with identical ranges, in order
    in both logs (a scan matching several, or out of order, is left out)."""
    index: dict[bytes, list[int]] = {}
    for j, r in enumerate(reference_records):
        index.setdefault(np.asarray(r.scan.ranges, dtype=float).tobytes(), []).append(j)
    out: list[tuple[int, int]] = []
    for i, r in enumerate(records):
        js = index.get(np.asarray(r.scan.ranges, dtype=float).tobytes(), [])
        if len(js) == 1 and (not out or js[0] > out[-1][1]):
            out.append((i, js[0]))
    return out


def carry_to_reference(records, reference_records, indices: Sequence[int]) -> list[tuple[float, float, float]]:
    """Poses of ``records[k]`` (k in ``indices``) in the reference log's frame: through the
    nearest anchor scan a, pose_ref(a) * inverse(pose(a)) * pose(k). Raises ValueError
    when the logs share no scan."""
    anchors = scan_anchors(records, reference_records)
    if not anchors:
        raise ValueError("the log and its reference log share no scan: cannot carry poses over")
    at = np.array([a for a, _ in anchors])
    out = []
    for k in indices:
        n = int(np.abs(at - k).argmin())
        i, j = anchors[n]
        out.append(tuple(float(v) for v in compose(reference_records[j].pose,
                                                    relative(records[i].pose, records[k].pose))))
    return out
