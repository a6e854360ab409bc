"""A replayed map against a log's hand-drawn topological truth (issue 11).

The truth (``--truth FILE``, format in docs/log-truth.md) lists place centres
in the log's frame; :mod:`perception.logtruth` does the pure scoring. This
module ties it to a replay: each visit's pose (where the robot stood nearest
the visit's place centre), a drifting log's poses carried into its corrected
log's frame (the corrected log is looked for beside the replayed one), the
truth counts of map.json, and the score line replay prints.
"""
from __future__ import annotations

import math
import os
from pathlib import Path
from typing import NamedTuple

from bridge.abduce.topomap import TopoMap
from bridge.report.truth import TruthCounts, partition_is_true
from perception.angles import wrap_angle
from perception.carmen import read_laser
from perception.logtruth import (
    LogTruth,
    MapScore,
    carry_to_reference,
    pass_recall,
    path_count,
    place_of_visit,
    route_passes,
    route_places,
    route_segments,
    score_map,
)


class ReplayTruth(NamedTuple):
    """The truth side of a replay: visits' true places, the truth's counts and the scores."""

    place_of_visit: list[int | None]
    counts: TruthCounts
    score: MapScore
    pass_recall: float | None  # passes of the route through truth places that got a visit
    exact: bool  # the map groups the visits as the truth does (the shared partition check)
    in_log_frame: bool  # the truth's places are in the replayed log's frame (drawable on run.png)


def truth_for_matched(truth: LogTruth, log_path: str) -> LogTruth:
    """The truth to score a scan-matched log against. Matching moves the poses out of
    the log's own frame; a truth drawn in that frame (no reference log) gets the log
    itself as its reference, so that the matched poses are carried back through the
    log's own scans (perception.logtruth.carry_to_reference), as a drifting log's are.
    A truth that already names a reference log is returned as it is."""
    if truth.reference_log is not None:
        return truth
    return truth._replace(reference_log=os.path.basename(os.path.normpath(log_path)))


def visit_record(seg, records, v: int) -> int:
    """The record of visit v where the robot stood nearest the visit's place centre."""
    return seg.visits[v].nearest_record(records)


def visit_poses(seg, records) -> list[tuple[float, float, float]]:
    """Each visit's pose (m, m, rad) in the log's frame."""
    poses = [records[visit_record(seg, records, v)].pose for v in range(len(seg.visits))]
    return [(p.x, p.y, float(wrap_angle(p.theta))) for p in poses]


def truth_frame(truth: LogTruth, records, log_path: str, indices):
    """Poses of ``records[indices]`` and of the whole trajectory in the truth's frame."""
    if truth.reference_log is None:
        return [tuple(records[i].pose) for i in indices], [r.pose[:2] for r in records]
    ref_path = Path(log_path).parent / truth.reference_log
    reference = read_laser(ref_path)
    poses = carry_to_reference(records, reference, indices)
    trajectory = [p[:2] for p in carry_to_reference(records, reference, range(len(records)))]
    return poses, trajectory


def score_replay(truth: LogTruth, seg, records, log_path: str, topo: TopoMap) -> ReplayTruth:
    """Score the preferred map of a replay against ``truth``. Raises OSError or
    ValueError when a drifting log's reference log is missing or shares no scan."""
    poses, trajectory = truth_frame(truth, records, log_path,
                                    [visit_record(seg, records, v) for v in range(len(seg.visits))])
    truth_of = place_of_visit(truth, poses)
    map_of = [topo.place_of.get(v) for v in range(len(seg.visits))]
    segments = [(s.place, s.to_place) for s in topo.undirected_segments()]
    score = score_map(truth, truth_of, map_of, segments, trajectory)
    met = set(route_places(truth, trajectory)) | {t for t in truth_of if t is not None}
    driven = route_segments(truth, trajectory)
    counts = TruthCounts(len(met), path_count(truth, driven), len(driven))
    spans = [(v.first, v.last) for v in seg.visits]
    passes = pass_recall(route_passes(truth, trajectory), spans, truth_of)
    own = [tuple(r.pose[:2]) for r in records]   # carried through the log's own scans unchanged: its frame
    in_frame = truth.reference_log is None or all(math.dist(a, b) < 1e-6 for a, b in zip(trajectory, own))
    return ReplayTruth(truth_of, counts, score, passes, partition_is_true(topo, truth_of), in_frame)


class PerceptionScore(NamedTuple):
    """Perception alone against the truth (no abducer): each visit's true place, the
    share of the route's passes through truth places that got a visit, and the passes
    that got more than one visit at their place (one pass read as several visits)."""

    place_of_visit: list[int | None]
    pass_recall: float | None
    passes: int
    split_passes: int


def score_perception(truth: LogTruth, seg, records, log_path: str) -> PerceptionScore:
    """Score a segmentation's visits against ``truth`` (see PerceptionScore)."""
    poses, trajectory = truth_frame(truth, records, log_path,
                                    [visit_record(seg, records, v) for v in range(len(seg.visits))])
    truth_of = place_of_visit(truth, poses)
    spans = [(v.first, v.last) for v in seg.visits]
    passes = route_passes(truth, trajectory)
    split = sum(sum(t == place and f <= last and l >= first for (f, l), t in zip(spans, truth_of)) > 1
                for place, first, last in passes)
    return PerceptionScore(truth_of, pass_recall(passes, spans, truth_of), len(passes), split)


def _ratio(x: float | None) -> str:
    return "-" if x is None else f"{x:.2f}"


def score_line(rt: ReplayTruth) -> str:
    """One line on the replay's scores against the truth."""
    s = rt.score
    return (f"truth: {rt.counts.num_places} true places met, {rt.counts.num_segments} true segments driven; "
            f"{s.visits_at_no_place} of {s.visits} visits at no true place; pass recall {_ratio(rt.pass_recall)}, "
            f"place recall {_ratio(s.place_recall)}, "
            f"same-place precision {_ratio(s.same_precision)} recall {_ratio(s.same_recall)}, "
            f"segment precision {_ratio(s.segment_precision)} recall {_ratio(s.segment_recall)}; "
            f"exact partition {'yes' if rt.exact else 'no'}")
