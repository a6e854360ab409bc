"""perception.jointstar: one star for the visits whose scans coincide (issue 11, session 13)."""
import math

from perception.jointstar import groups_of, one_core, with_joint_stars
from perception.segconfig import SegmentConfig, Visit
from perception.segment import segment_run
from perception.star import Star
from tests.perception import synthetic as syn

FRONT = dict(step=0.5, n_beams=181, fov=math.pi)  # a recorded log's front laser, a scan every half metre


def test_groups_are_cliques_of_coincident_visits_not_chains():
    assert groups_of([(0, 12), (0, 14), (12, 14)], 20) == [[0, 12, 14]]
    # 26-27 a room's two visits, 28 at the junction in front of it coincides with 26 and 25;
    # 23-25 the junction's: no group joins the room with the junction
    assert groups_of([(23, 25), (25, 28), (26, 27), (26, 28)], 30) == [[23, 25], [26, 27]]
    assert groups_of([(4, 9), (9, 39), (39, 46)], 50) == [[4, 9], [39, 46]]   # a chain: two groups
    assert groups_of([], 5) == []


def _t_junction_passes():
    """A T junction passed twice: west to east along the through corridor, then back
    from the east end and down the stem. A front laser reads the two passes differently."""
    world = syn.corridor_t()
    records = syn.drive(world, [(-8.0, 0.0), (8.0, 0.0), (0.0, 0.0), (0.0, -8.0)], **FRONT)
    return records, segment_run(records, SegmentConfig())


def test_the_visits_of_a_group_share_one_star_and_stay_tied():
    records, seg = _t_junction_passes()
    at_t = [v for v, visit in enumerate(seg.visits) if math.dist(visit.core_xy, (0.0, 0.0)) < 1.5]
    assert len(at_t) == 2
    joint = with_joint_stars(records, seg, [tuple(at_t)])
    a, b = (joint.visits[v] for v in at_t)
    assert a.star is b.star and a.star.is_place()
    def read(star):
        return sorted((d.law, round(math.degrees(d.heading_rad)) % 360) for d in star.dstates)
    # the T as either pass reads it: the through corridor, the stem, the stem's inward dead end
    assert read(a.star) == read(seg.visits[at_t[0]].star) == [("deadend", 90), ("midline", 0), ("midline", 180),
                                                              ("midline", 270)]
    assert a.arrive_dstate is None and b.leave_dstate is None            # the log's first and last visit
    assert len(joint.travels) == len(seg.travels) == len(joint.visits) - 1
    for k, t in enumerate(joint.travels):
        assert t.leave_dstate is not None and t.arrive_dstate is not None
        assert t.length_m == seg.travels[k].length_m
    assert any("one star read" in n for n in joint.notes)


def test_no_pairs_leave_the_segmentation_as_it_was():
    records, seg = _t_junction_passes()
    same = with_joint_stars(records, seg, [])
    assert [v.star for v in same.visits] == [v.star for v in seg.visits]
    assert same.travels == seg.travels


def test_two_visits_share_a_reading_only_when_they_read_one_place_core():
    """Intel's case in small: a visit at a room's door core and one at the hall core
    2.2 m away stood within P4's reach; their cores lie outside each other's free disc."""
    def visit(x, clear):
        return Visit(0, 0, (x, 0.0), Star((), (x, 0.0), (), clear), None, None)
    assert one_core(visit(0.0, 0.85), visit(0.3, 0.9))
    assert not one_core(visit(0.0, 0.85), visit(2.2, 1.5))
    assert one_core(visit(0.0, 0.0), visit(2.2, 1.5))      # a core of unknown size: as before
