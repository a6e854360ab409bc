import math

from perception.angles import angle_diff
from perception.detector import PlaceDetector, star_from_scans
from perception.segment import segment_run
from perception.star import TRAVELABLE
from perception.stays import merge_turn_backs
from tests.perception import synthetic as syn


def test_detector_enters_and_leaves_a_junction():
    world = syn.corridor_t()
    det = PlaceDetector()
    entered_at = left_at = None
    for r in syn.drive(world, [(-6.0, 0.0), (6.0, 0.0)]):
        st = det.update(r.scan, r.pose)
        if st.entered and entered_at is None:
            entered_at = r.pose.x
        if st.left and left_at is None:
            left_at = r.pose.x
    assert entered_at is not None and -3.0 < entered_at < 0.0
    assert left_at is not None and 0.0 < left_at < 3.0


def test_run_through_two_junctions_gives_two_visits_and_a_travel():
    world = syn.two_tees()
    records = syn.drive(world, [(-4.0, -8.0), (-4.0, 0.0), (4.0, 0.0), (4.0, -8.0)])
    seg = segment_run(records)
    assert len(seg.visits) == 2
    assert [round(v.core_xy[0]) for v in seg.visits] == [-4, 4]
    for v in seg.visits:
        assert len(v.star.dstates) == 4 and v.star.num_fragments == 2
    (travel,) = seg.travels
    a, b = seg.visits
    leave = a.star.dstates[travel.leave_dstate]
    arrive = b.star.dstates[travel.arrive_dstate]
    assert leave.law in TRAVELABLE and angle_diff(leave.heading_rad, 0.0) < 0.3
    assert angle_diff(arrive.heading_rad, 0.0) < 0.3
    assert b.star.dstates[arrive.reverse_index].law in TRAVELABLE
    assert 3.0 < travel.length_m < 8.0


def test_turn_back_in_a_corridor_is_no_travel():
    world = syn.two_tees()
    records = syn.drive(world, [(-4.0, -8.0), (-4.0, 0.0), (-1.0, 0.0), (-4.0, 0.0), (-8.0, 0.0)])
    seg = segment_run(records)
    assert len(seg.visits) == 1
    assert seg.travels == ()


def test_merged_visit_keeps_the_core_of_its_longest_part():
    raw = [(0, 0, (0.0, 0.0)), (2, 9, (1.0, 0.0)), (20, 22, (9.0, 0.0))]
    assert merge_turn_backs(raw, 1.5) == [(0, 9, (1.0, 0.0)), (20, 22, (9.0, 0.0))]


def test_sparse_front_laser_still_sees_the_whole_junction():
    """A recorded log's case: 180-degree scans every 0.5 m, gathered over the approach and the stay."""
    world = syn.corridor_t()
    records = syn.drive(world, [(-5.0, 0.0), (0.0, 0.0), (0.0, -5.0)], step=0.5, n_beams=181, fov=math.pi)
    star = star_from_scans([(r.scan, r.pose) for r in records if math.hypot(r.pose.x, r.pose.y) <= 4.0],
                           (0.0, 0.0), arrival_heading=0.0)
    assert star is not None and star.is_place()
    assert len(star.dstates) == 4 and star.num_fragments == 2
