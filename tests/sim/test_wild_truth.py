"""The ground-truth rule on hand-drawn worlds, beyond the right-angled comfort
band, and the wild-office family built on it.

Each small world below is drawn by hand and its true places, stars, paths and
segments are stated by hand (from SPEC section 1's star semantics and the
law rule of sim/laws.py), then compared with what sim.truth computes.
"""
import math

import numpy as np
import pytest

from sim.corridors import corridor, network_world
from sim.geometry import Pose, union_boundary
from sim.laws import BUILDING_BAND, TRAVEL_LAWS, LawBand
from sim.robot import Robot
from sim.truth import truth_from_graph
from sim.wildoffice import APART_DEG, PAIR_DEG, angles_ok, wild_office
from sim.world import World
from sim.worlds import NoSuchWorld, load

BENT_T = [(0.0, 0.0), (-10.0, 0.0), (10.0, 1.5), (0.0, -8.0)]   # junction, west, east (8.5 deg up), south
T_EDGES = [(0, 1), (0, 2), (0, 3)]


def _laws(truth, place):
    return [d.law for d in truth.places[place].star]


def test_bent_t_junction_within_pair_tol_is_one_path_through():
    walls = network_world("t", BENT_T, T_EDGES).walls
    truth = truth_from_graph(walls, BENT_T, T_EDGES, pair_tol=math.radians(15))
    # by hand: the west-east corridor continues through the junction (bent 8.5
    # degrees), the stem ends there: 4 dstates, the inward one (north) blocked
    assert len(truth.places) == 4
    star = truth.places[0].star
    assert len(star) == 4
    north = min(range(4), key=lambda i: abs(star[i].heading - math.pi / 2))
    assert star[north].law == "deadend"
    assert sorted(_laws(truth, 0)) == ["deadend", "midline", "midline", "midline"]
    east = min(range(4), key=lambda i: abs((star[i].heading - math.atan2(1.5, 10.0) + math.pi)
                                          % (2 * math.pi) - math.pi))
    west = min(range(4), key=lambda i: abs(star[i].heading - math.pi))
    assert star[east].reverse == west                       # one fragment through the junction
    assert truth.num_segments() == 3 and truth.num_paths() == 2   # west-east, and the stem


def test_bent_t_junction_with_the_exact_rule_is_three_paths_ending_there():
    walls = network_world("t", BENT_T, T_EDGES).walls
    truth = truth_from_graph(walls, BENT_T, T_EDGES)          # default: only exactly straight pairs
    assert len(truth.places[0].star) == 6                    # three fragments, each ending here
    assert truth.num_paths() == 3 and truth.num_segments() == 3


def test_y_junction_has_three_paths_ending_at_it():
    nodes = [(0.0, 0.0)] + [(10 * math.cos(a), 10 * math.sin(a)) for a in (0.0, 2.0944, 4.1888)]
    edges = [(0, 1), (0, 2), (0, 3)]
    walls = network_world("y", nodes, edges).walls
    truth = truth_from_graph(walls, nodes, edges, pair_tol=math.radians(15))
    # by hand: no two corridors near opposite (60 degrees off): each ends at the junction
    assert len(truth.places[0].star) == 6
    assert sum(d.law in TRAVEL_LAWS for d in truth.places[0].star) == 3
    assert truth.num_paths() == 3
    assert [len(p.star) for p in truth.places[1:]] == [2, 2, 2]   # dead ends: out + blocked in


def test_diagonal_corridor_between_two_dead_ends():
    nodes = [(0.0, 0.0), (8.0 * math.cos(0.65), 8.0 * math.sin(0.65))]   # 37 degrees
    w = network_world("d", nodes, [(0, 1)])
    t = w.truth
    assert [sorted(_laws(t, p)) for p in (0, 1)] == [["deadend", "midline"]] * 2
    out = [d for d in t.places[0].star if d.law == "midline"][0]
    assert abs(out.heading - 0.65) < 1e-9
    assert t.num_paths() == 1 and t.num_segments() == 1


def test_four_metre_corridor_is_a_corridor_whatever_the_robot_band():
    # walls 2 m from the axis: within the building band's 2.5 m (a corridor is at
    # most 5 m wide); the end wall 2 m behind each place (corridors extend half
    # their width): blocked. By hand: two dead ends, each (midline out, deadend in).
    w = network_world("wide", [(0.0, 0.0), (12.0, 0.0)], [(0, 1)], widths=4.0)
    assert [sorted(_laws(w.truth, p)) for p in (0, 1)] == [["deadend", "midline"]] * 2
    w = network_world("narrow", [(0.0, 0.0), (12.0, 0.0)], [(0, 1)], widths=1.2)
    assert [sorted(_laws(w.truth, p)) for p in (0, 1)] == [["deadend", "midline"]] * 2


def test_four_metre_l_corner_blocks_both_inward_dstates():
    nodes = [(0.0, 0.0), (14.0, 0.0), (14.0, 12.0)]
    w = network_world("wide-l", nodes, [(0, 1), (1, 2)], widths=4.0)
    # by hand: the corner (place 1) ends both corridors; each inward dstate runs
    # 2 m into the other corridor's far wall
    assert sorted(_laws(w.truth, 1)) == ["deadend", "deadend", "midline", "midline"]


def test_wide_stem_meeting_a_wide_corridor_at_50_degrees_ends_at_its_far_wall():
    # a 4 m corridor west-east through a junction at (0, 0); a 4 m stem leaves it
    # to the south-west, 50 degrees from the west arm. By hand: west-east is one
    # path through; the stem ends here, its inward dstate (north-east, 50 deg)
    # crosses the through corridor to its north wall 2 / sin(50) = 2.6 m away:
    # beyond the 2.5 m blocked range, but every point on the way lies within 2 m
    # of that wall (corridor-wide space): deadend, not a travelable fragment
    stem = (10 * math.cos(math.radians(230)), 10 * math.sin(math.radians(230)))
    nodes = [(0.0, 0.0), (-12.0, 0.0), (12.0, 0.0), stem]
    edges = [(0, 1), (0, 2), (0, 3)]
    w = network_world("wide-y", nodes, edges, widths=4.0)
    truth = truth_from_graph(w.walls, nodes, edges, pair_tol=math.radians(PAIR_DEG))
    star = {round(math.degrees(d.heading)) % 360: d.law for d in truth.places[0].star}
    assert star == {0: "midline", 180: "midline", 230: "midline", 50: "deadend"}
    assert truth.num_paths() == 2 and truth.num_segments() == 3


def _hall_world(hall: float, width: float = 2.0) -> World:
    """A ``width`` m corridor from (0, 0) east into a ``hall`` m square hall centred at (12, 0)."""
    free = [corridor((0.0, 0.0), (12.0, 0.0), width),
            np.array([[12 - hall / 2, -hall / 2], [12 + hall / 2, -hall / 2],
                      [12 + hall / 2, hall / 2], [12 - hall / 2, hall / 2]])]
    walls = union_boundary(free)
    nodes, edges = [(0.0, 0.0), (12.0, 0.0)], [(0, 1)]
    return World("hall", walls, Pose(0.0, 0.0, 0.0), truth_from_graph(walls, nodes, edges), {})


@pytest.mark.parametrize("hall", [6.0, 8.0])
def test_hall_at_a_corridor_end_is_open_space(hall):
    # by hand: the hall's far wall is half the hall (3-4 m) beyond its centre, its
    # side walls as far: beyond the corridor band, so the inward dstate is none;
    # the way back out is the 2 m corridor: midline
    t = _hall_world(hall).truth
    star = {round(math.degrees(d.heading)) % 360: d.law for d in t.places[1].star}
    assert star == {0: "none", 180: "midline"}


def test_passage_wider_than_a_corridor_reads_none():
    # 5.6 m between walls: 2.8 m each side, beyond the building's 2.5 m corridor
    # band (wider than any corridor, as wide as a small hall): open space
    w = network_world("wider", [(0.0, 0.0), (14.0, 0.0)], [(0, 1)], widths=5.6)
    assert "none" in _laws(w.truth, 0) and not set(_laws(w.truth, 0)) & set(TRAVEL_LAWS)


def test_corridor_along_a_hall_side_follows_its_one_wall():
    # a 2 m corridor whose north wall opens over 8 m into a 10 m deep hall: for
    # the stretch beside the hall only the south wall is near (leftwall heading
    # west: the wall on the left is south). By hand from the place at (0, 0)
    # heading east: support from 1 m, the hall from x = 1.5: the south wall is on
    # the right, the north side open beyond 3 m: rightwall.
    free = [corridor((0.0, 0.0), (16.0, 0.0), 2.0),
            np.array([[1.5, 0.5], [9.5, 0.5], [9.5, 10.5], [1.5, 10.5]])]
    walls = union_boundary(free)
    t = truth_from_graph(walls, [(0.0, 0.0), (16.0, 0.0)], [(0, 1)])
    east = min(t.places[0].star, key=lambda d: abs((d.heading + math.pi) % (2 * math.pi) - math.pi))
    assert east.law == "rightwall"


def test_truth_topology_does_not_depend_on_the_law_band():
    # the same world under a narrow (1.5 m) and the building (2.5 m) band: the
    # same places, star headings, reverses and segments; only the laws may differ
    world = wild_office(3, 3001)
    nodes = [(p.x, p.y) for p in world.truth.places]
    edges = [(a, b) for a, _, b, _ in world.truth.segments]
    solid = np.concatenate([world.walls, world.glass])
    narrow = truth_from_graph(solid, nodes, edges, pair_tol=math.radians(PAIR_DEG), band=LawBand(1.5, 2.0, 1.5))
    wide = truth_from_graph(solid, nodes, edges, pair_tol=math.radians(PAIR_DEG), band=BUILDING_BAND)
    assert narrow.segments == wide.segments
    assert [[(d.heading, d.reverse) for d in p.star] for p in narrow.places] == \
        [[(d.heading, d.reverse) for d in p.star] for p in wide.places]
    assert narrow.num_paths() == wide.num_paths() and narrow.num_segments() == wide.num_segments()
    assert [d.law for p in narrow.places for d in p.star] != [d.law for p in wide.places for d in p.star]


def test_loop_larger_than_the_lpm():
    side = 30.0                                  # a 120 m ring: far beyond the 16 m LPM
    nodes = [(0.0, 0.0), (side, 0.0), (side, side), (0.0, side)]
    w = network_world("ring", nodes, [(0, 1), (1, 2), (2, 3), (3, 0)])
    t = w.truth
    # by hand: four corners, each two fragments ending there (out + blocked in)
    assert len(t.places) == 4 and t.num_paths() == 4 and t.num_segments() == 4
    for p in range(4):
        assert sorted(_laws(t, p)) == ["deadend", "deadend", "midline", "midline"]


def _glass_world() -> World:
    """A 2 m corridor from (0, 0) to a dead end at (10, 0); behind its end wall
    line x = 11 a 4 x 6 m room, joined to it by free space but closed by glass."""
    free = [corridor((0.0, 0.0), (10.0, 0.0), 2.0), np.array([[10.9, -3.0], [15.0, -3.0], [15.0, 3.0], [10.9, 3.0]])]
    walls = union_boundary(free)
    glass = np.array([[11.0, -1.0, 11.0, 1.0]])
    nodes, edges = [(0.0, 0.0), (10.0, 0.0)], [(0, 1)]
    truth = truth_from_graph(np.concatenate([walls, glass]), nodes, edges)
    return World("glass", walls, Pose(0.0, 0.0, 0.0), truth, {}, glass)


def test_glass_is_solid_for_the_truth_and_the_robot_but_not_for_the_laser():
    w = _glass_world()
    # by hand: the corridor ends at the glass 1 m past place 1: its inward dstate is blocked
    assert sorted(_laws(w.truth, 1)) == ["deadend", "midline"]
    robot = Robot(w, Pose(9.0, 0.0, 0.0), seed=0)
    ahead = robot.scan.ranges[len(robot.scan.ranges) // 2]
    assert ahead > 5.0                           # the laser sees the room's far wall at x = 15
    for _ in range(60):                          # drive 3 m east: the glass stops the disc
        robot.step(0.5, 0.0)
    assert robot.pose.x < 11.0 - 0.2
    assert World.from_dict(w.to_dict()).glass.tolist() == w.glass.tolist()


def test_wild_offices_keep_the_angle_rules_and_are_reproducible():
    seen_shear = False
    for size, seed in ((3, 0), (4, 1), (5, 2)):
        w = load(f"wild-office:{size}:{seed}")
        t = w.truth
        nodes = [(p.x, p.y) for p in t.places]
        edges = [(a, b) for a, _, b, _ in t.segments]
        assert angles_ok(nodes, edges, PAIR_DEG, APART_DEG)
        assert w.walls.tolist() == wild_office(size, seed).walls.tolist()
        for a, b in edges:
            h = math.degrees(math.atan2(nodes[b][1] - nodes[a][1], nodes[b][0] - nodes[a][0])) % 90
            seen_shear |= 5 < h < 85
        for p in t.places:
            assert w.is_free(p.x, p.y, 0.5), (w.name, p)
    assert seen_shear                            # corridors off the world axes
    assert load("wild-office:4:1").walls.tolist() != load("wild-office:4:2").walls.tolist()


def test_wild_office_has_what_the_comfort_band_lacks():
    worlds = [load(f"wild-office:4:{s}") for s in range(4)]
    widths = [x for w in worlds for x in w.meta["widths"]]
    assert min(widths) < 1.6 and max(widths) > 3.0
    assert sum(w.meta["glass"] for w in worlds) > 0 and sum(w.meta["boxes"] for w in worlds) > 0
    assert all(w.meta["halls"] for w in worlds)
    assert {"door", "room"} & {k for w in worlds for k in w.meta["openings"]}
    capped = load("wild-office:4:0:3")
    assert max(capped.meta["widths"]) <= 3.0 and capped.name == "wild-office:4:0:3"
    with pytest.raises(NoSuchWorld, match="wild-office:SIZE:SEED"):
        load("wild-office:x:1")
