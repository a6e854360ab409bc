"""perception.logtruth: true places of visits and map scores, on hand-made cases.

The building of these cases: an L of three places, A (0, 0) - B (10, 0) - C (10, 10),
segments A-B and B-C; the route drives A -> B -> C and back to B."""
import json
import math
from pathlib import Path

import numpy as np
import pytest

from perception.angles import angle_diff
from perception.carmen import LaserRecord
from perception.logtruth import (
    LogTruth,
    TruthFormatError,
    TruthPlace,
    carry_to_reference,
    load_truth,
    map_place_truth,
    pass_recall,
    path_count,
    place_of_visit,
    route_passes,
    route_places,
    route_segments,
    scan_anchors,
    score_map,
)
from perception.lpm import Pose, Scan

TRUTH_DIR = Path(__file__).resolve().parents[1] / "data" / "truth"

L = LogTruth((TruthPlace(0, 0.0, 0.0, 1.5, "end"), TruthPlace(1, 10.0, 0.0, 1.5, "turn"),
              TruthPlace(2, 10.0, 10.0, 3.0, "hall")), frozenset({(0, 1), (1, 2)}))
ROUTE = [(x, 0.0) for x in np.arange(0, 10.01, 0.5)] + [(10.0, y) for y in np.arange(0, 10.01, 0.5)] \
    + [(10.0, y) for y in np.arange(10, -0.01, -0.5)]
POSES = [(0.2, 0.1), (9.5, 0.4), (10.0, 8.0), (10.3, -0.2)]  # visits at A, B, C, B


def test_place_of_visit_is_nearest_place_within_its_own_radius():
    assert place_of_visit(L, [(1.4, 0.0), (1.6, 0.0), (10.0, 7.2), (10.0, 6.9), (5.0, 5.0)]) == [0, None, 2, None, None]
    two = LogTruth((TruthPlace(0, 0.0, 0.0, 2.0, "room"), TruthPlace(1, 2.0, 0.0, 2.0, "room")), frozenset())
    assert place_of_visit(two, [(0.9, 0.0), (1.1, 0.0)]) == [0, 1]


def test_route_places_and_segments_come_from_the_trajectory():
    assert route_places(L, ROUTE) == [0, 1, 2, 1]
    assert route_segments(L, ROUTE) == {(0, 1), (1, 2)}
    assert route_segments(L, [(0, 0), (5, 0)]) == frozenset()


def test_paths_continue_straight_through_places_and_end_at_turns():
    assert path_count(L, L.segments) == 2  # the L: its turn B ends the path
    assert path_count(L, {(0, 1)}) == 1 and path_count(L, set()) == 0
    # a plus (centres a little off line, 10 degrees) is two paths; a chain of three is one
    plus = LogTruth(tuple(TruthPlace(i, x, y, 1.0, "junction") for i, (x, y) in
                          enumerate([(0, 0), (-5, 0.9), (5, 0), (0, 5), (0.9, -5)])),
                    frozenset({(0, 1), (0, 2), (0, 3), (0, 4)}))
    assert path_count(plus, plus.segments) == 2
    chain = LogTruth(tuple(TruthPlace(i, 5.0 * i, 0.5 * (i % 2), 1.0, "end") for i in range(3)),
                     frozenset({(0, 1), (1, 2)}))
    assert path_count(chain, chain.segments) == 1
    # a bend beyond the tolerance (40 degrees off straight) is a turn: two paths
    bend = chain._replace(places=(TruthPlace(0, 0.0, 0.0, 1.0, "end"), TruthPlace(1, 5.0, 0.0, 1.0, "turn"),
                                  TruthPlace(2, 5 + 5 * math.cos(math.radians(40)),
                                             5 * math.sin(math.radians(40)), 1.0, "end")))
    assert path_count(bend, bend.segments) == 2 and path_count(bend, bend.segments, straight_deg=45) == 1


def test_passes_through_places_and_the_share_perception_made_visits_of():
    passes = route_passes(L, ROUTE)
    assert [p for p, _, _ in passes] == [0, 1, 2, 1]
    (a0, a1), (b0, b1) = passes[0][1:], passes[1][1:]
    assert a0 == 0 and a1 < b0 <= b1
    # visits of the first two passes only, and one at the wrong place over the third
    spans = [(a0, a1), (b0, b1), passes[2][1:]]
    assert pass_recall(passes, spans, [0, 1, 0]) == 0.5
    assert pass_recall(passes, spans + [passes[3][1:]], [0, 1, 2, 1]) == 1.0
    assert pass_recall([], [], []) is None


def test_the_true_map_scores_one_everywhere():
    truth_of = place_of_visit(L, POSES)
    s = score_map(L, truth_of, [7, 8, 9, 8], [(7, 8), (8, 9)], ROUTE)
    assert (s.place_recall, s.same_precision, s.same_recall, s.segment_precision, s.segment_recall) == (1, 1, 1, 1, 1)
    assert s.visits_at_no_place == 0 and s.places_visited == 3


def test_a_split_place_loses_same_place_recall_not_precision():
    # the map gives B's two visits two places: the one true same pair is missed
    s = score_map(L, [0, 1, 2, 1], [0, 1, 2, 3], [(0, 1), (1, 2), (2, 3)], ROUTE)
    assert s.same_precision is None and s.same_recall == 0.0
    # segments: 0-1 is A-B, 1-2 is B-C, 2-3 is C-B again: three right, both truth segments hit
    assert s.segment_precision == 1.0 and s.segment_recall == 1.0


def test_a_merged_place_loses_same_place_precision():
    # A and B's first visit grouped as one place: 3 same pairs claimed, 1 true
    s = score_map(L, [0, 1, 2, 1], [0, 0, 2, 0], [(0, 2)], ROUTE)
    assert s.same_precision == pytest.approx(1 / 3) and s.same_recall == 1.0
    assert s.place_recall == 1.0


def test_a_visit_at_no_true_place_and_a_wrong_segment_count():
    s = score_map(L, [0, None, 2, 1], [0, 1, 2, 3], [(0, 1), (0, 2)], ROUTE)
    assert s.visits_at_no_place == 1
    # map place 1 stands for no true place; 0-2 is A-C, no truth segment: no segment right
    assert s.segment_precision == 0.0 and s.segment_recall == 0.0
    assert s.place_recall == 1.0  # A, B, C each still have a visit


def test_place_recall_counts_places_the_route_entered_but_no_visit_is_at():
    s = score_map(L, [0, 2], [0, 1], [(0, 1)], ROUTE)
    assert s.place_recall == pytest.approx(2 / 3) and s.places_visited == 3


def test_map_place_stands_for_its_commonest_true_place():
    assert map_place_truth([0, 0, 1, None, None, 2], [5, 5, 5, 6, 6, 6]) == {5: 0, 6: None}
    assert map_place_truth([1, 0], [3, 3]) == {3: 0}  # tie: smaller id
    assert map_place_truth([None, 4], [3, 3]) == {3: 4}  # tie: a true place over none


def _write(tmp_path, obj) -> Path:
    p = tmp_path / "t.truth.json"
    p.write_text(json.dumps(obj))
    return p


@pytest.mark.parametrize("obj, words", [
    ({"places": [{"id": 1, "x": 0, "y": 0}], "segments": []}, "ids must be"),
    ({"places": [{"id": 0, "x": 0, "y": 0}], "segments": [[0, 0]]}, "two different places"),
    ({"places": [{"id": 0, "x": 0, "y": 0, "r": -1}], "segments": []}, "radius"),
    ({"places": [{"id": 0, "x": "a", "y": 0}], "segments": []}, "bad place"),
    ([1, 2], "JSON object"),
])
def test_bad_truth_files_name_the_file_and_the_fault(tmp_path, obj, words):
    with pytest.raises(TruthFormatError, match=words) as err:
        load_truth(_write(tmp_path, obj))
    assert "t.truth.json" in str(err.value)


def test_the_shared_log_fixtures_load_and_the_raw_log_resolves_to_intel():
    for name in ("intel-corrected", "freiburg-079-corrected", "csail-corrected"):
        t = load_truth(TRUTH_DIR / f"{name}.truth.json")
        assert len(t.places) >= 10 and t.segments and t.reference_log is None
        assert all(a in range(len(t.places)) and b in range(len(t.places)) for a, b in t.segments)
    raw = load_truth(TRUTH_DIR / "intel-raw-odometry.truth.json")
    assert raw.reference_log == "intel-corrected.log.gz" and raw.log == "intel-raw-odometry.clf.gz"
    assert raw.places == load_truth(TRUTH_DIR / "intel-corrected.truth.json").places


def _rec(ranges, pose) -> LaserRecord:
    scan = Scan(np.array(ranges, dtype=float), np.zeros(len(ranges)), 50.0)
    return LaserRecord(scan, Pose(*pose), Pose(*pose), 0.0)


def test_poses_are_carried_into_the_reference_frame_through_shared_scans():
    # the drifting log's frame is the reference's turned 90 degrees and shifted by (5, 0)
    def drift(x, y, th):
        return (5 + -y, x, th + math.pi / 2)
    ref_poses = [(0, 0, 0), (1, 0, 0), (2, 0, 0.5), (3, 1, 1.0)]
    ref = [_rec([k + 1.0, 2.0], p) for k, p in enumerate(ref_poses)]
    raw = [_rec([9.0, 9.0], drift(0.5, 0, 0)), _rec([2.0, 2.0], drift(*ref_poses[1])),
           _rec([7.0, 7.0], drift(2.5, 0.2, 0.3)), _rec([4.0, 2.0], drift(*ref_poses[3]))]
    assert scan_anchors(raw, ref) == [(1, 1), (3, 3)]
    got = carry_to_reference(raw, ref, [0, 2, 3])
    for (x, y, th), want in zip(got, [(0.5, 0, 0), (2.5, 0.2, 0.3), ref_poses[3]]):
        assert (x, y) == pytest.approx(want[:2], abs=1e-9)
        assert angle_diff(th, want[2]) == pytest.approx(0, abs=1e-9)
    with pytest.raises(ValueError, match="share no scan"):
        carry_to_reference(raw[:1], ref, [0])
