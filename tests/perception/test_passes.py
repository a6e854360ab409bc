"""perception.passes / passgrid / tubestar: places read pass by pass (issue 11)."""
import math

import numpy as np

from perception.gateways import Gateway
from perception.grid_rays import GridFrame
from perception.lpm import FREE, LpmConfig, build_lpm
from perception.passes import PassConfig, detect_places, route_crosses
from perception.passgrid import PassGrid
from perception.skeleton import SkeletonConfig, build_skeleton_graph, free_space
from perception.skeleton_cache import build_cached_skeleton_graph
from perception.tubestar import tube_star
from tests.perception import synthetic as syn

SPARSE = dict(step=0.5, n_beams=181, fov=math.pi)  # a recorded log: 180-degree scans every half metre


def test_the_pass_grid_adds_and_takes_away_scans_exactly():
    records = syn.drive(syn.corridor_t(), [(-5.0, 0.0), (0.0, 0.0), (0.0, -5.0)], **SPARSE)
    cfg = LpmConfig(resolution_m=0.1)
    grid = PassGrid(np.array([r.pose[:2] for r in records]), cfg)
    window = {i: (r.scan, r.pose) for i, r in enumerate(records)}
    grid.set_window(window)
    crop = grid.crop((0.0, 0.0)).occupancy
    lpm = build_lpm(window.values(), (0.0, 0.0), cfg).occupancy()
    assert (crop == lpm).mean() > 0.97 and (crop == FREE).sum() > 500  # the LPM's update, summed
    grid.set_window({})
    assert np.abs(grid.sum).max() < 1e-4


def test_a_sparse_pass_through_a_junction_is_one_detection_at_it():
    records = syn.drive(syn.corridor_t(), [(-6.0, 0.0), (0.0, 0.0), (0.0, -6.0)], **SPARSE)
    found = detect_places(records)
    assert len(found) == 1
    assert math.dist(found[0][2], (0.0, 0.0)) < 1.0


def test_two_junctions_give_two_detections_in_order():
    records = syn.drive(syn.two_tees(), [(-4.0, -8.0), (-4.0, 0.0), (4.0, 0.0), (4.0, -8.0)], **SPARSE)
    found = detect_places(records)
    assert [round(c[0]) for _, _, c in found] == [-4, 4]
    assert found[0][1] < found[1][0]


def test_a_door_driven_past_is_a_place_only_by_the_seen_rule():
    records = syn.drive(syn.corridor_with_door(), [(-6.0, 0.0), (6.0, 0.0)], **SPARSE)
    assert detect_places(records, PassConfig(door_rule="never")) == []
    assert detect_places(records, PassConfig(door_rule="crossed")) == []
    seen = detect_places(records, PassConfig(door_rule="seen"))
    assert len(seen) == 1 and abs(seen[0][2][0]) < 1.0


def test_a_door_the_route_goes_through_is_a_place_by_the_crossed_rule():
    route = [(-6.0, 0.0), (0.0, 0.0), (0.0, 3.0), (0.0, 0.0), (6.0, 0.0)]
    records = syn.drive(syn.corridor_with_door(), route, **SPARSE)
    crossed = detect_places(records, PassConfig(door_rule="crossed"))
    assert any(abs(c[0]) < 1.0 and abs(c[1]) < 1.0 for _, _, c in crossed)


def test_route_crosses_a_gateway_line_only_when_it_goes_through_it():
    gw = Gateway((0.0, 1.0), ((-0.45, 1.0), (0.45, 1.0)), math.pi / 2, 0.45, False, -1, -1)
    assert route_crosses(np.array([[0.0, 0.0], [0.1, 2.0]]), gw)
    assert not route_crosses(np.array([[-3.0, 0.0], [3.0, 0.0]]), gw)


def _tube_star_at(world, centre):
    lpm = syn.lpm_at(world, [(centre[0], centre[1], a) for a in (0.0, math.pi / 2, math.pi, -math.pi / 2)])
    _, _, _, (clearance, _) = free_space(lpm.occupancy(), lpm.resolution)
    return tube_star(clearance, GridFrame(lpm.origin, lpm.resolution), centre)


def test_the_tube_star_of_a_crossing_is_two_fragments_through_it():
    star = _tube_star_at(syn.corridor_plus(), (0.0, 0.0))
    assert len(star.dstates) == 4 and star.num_fragments == 2 and all(d.outward for d in star.dstates)
    headings = sorted(round(math.degrees(d.heading_rad)) % 360 for d in star.dstates)
    assert all(min(abs(h - t), 360 - abs(h - t)) <= 6 for h, t in zip(headings, (0, 90, 180, 270)))


def test_the_tube_star_of_a_tee_has_a_fragment_that_ends_there():
    star = _tube_star_at(syn.corridor_t(), (0.0, 0.0))
    assert len(star.dstates) == 4 and star.num_fragments == 2
    (inward,) = [d for d in star.dstates if not d.outward]
    assert inward.law == "deadend" and abs(math.degrees(inward.heading_rad) - 90) <= 6
    for i, d in enumerate(star.dstates):  # reverse pairs are symmetric
        assert star.dstates[d.reverse_index].reverse_index == i


def _graph_key(graph):
    return ([(eid, e.a, e.b, e.path.tolist()) for eid, e in graph.edges.items()],
            {n: tuple(p) for n, p in graph.nodes.items()})


def test_the_cached_skeleton_graph_is_the_skeleton_graph():
    for world, centre in ((syn.corridor_plus(), (0.0, 0.0)), (syn.two_tees(), (0.0, 0.0)),
                          (syn.corridor_with_door(), (0.0, 0.0))):
        lpm = syn.lpm_at(world, [(centre[0] + dx, centre[1], a) for dx in (-3.0, 0.0, 3.0)
                                 for a in (0.0, math.pi / 2, math.pi, -math.pi / 2)], LpmConfig(resolution_m=0.1))
        for config in (SkeletonConfig(), SkeletonConfig(min_frontier_m=0.7)):
            plain = build_skeleton_graph(lpm.occupancy(), lpm.resolution, config)
            cached = build_cached_skeleton_graph(lpm.occupancy(), lpm.resolution, config)
            assert len(plain.edges) >= 3
            assert _graph_key(plain) == _graph_key(cached)
            assert (plain.frontier == cached.frontier).all()
            for node in plain.nodes:
                assert plain.incident(node) == cached.incident(node)
