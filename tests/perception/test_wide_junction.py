"""A wide junction's star the same from either of its branch points (issue 13, session 13).

A wide junction's medial axis branches twice; the robot's place core can be either
branch point (or a turn node between them). Three rules, each asked only with the
wild-office settings:

- ``through_junctions``: no constriction lies inside the maximal disc of the junction an
  edge from the core ends at (the clearance falls there only because the edge ends); the
  walk goes on into that junction's other edges (develop ``wild-office:3:3002`` place 3,
  visit 5: one gateway at the second branch point stood for two corridors);
- ``one_per_opening``: two walks reaching one corridor's mouth by the two sides of a loop
  of medial axis give one gateway, not two (``3:3002`` place 4, visit 27);
- ``wide_walls_midline``: a wall-following law the narrow band names off the axis of a
  3-5 m corridor is ``midline`` when the wide band sees the other wall too (the truth's
  building band; ``wild-office:4:3001`` visits 5 and 18).
"""
from __future__ import annotations

import math

import numpy as np

from perception.gateways import (Gateway, GatewayConfig, _constriction, first_constriction,
                                 one_per_opening, place_gateways)
from perception.grid_rays import GridFrame
from perception.lawband import WIDE_LAW_OPEN_M, WIDE_LAW_WALL_M
from perception.skeleton import SkeletonGraph
from perception.star import LEFTWALL, MIDLINE, StarConfig, control_law

RES = 0.05
WIDE = (WIDE_LAW_WALL_M, WIDE_LAW_OPEN_M)


def _line(a, b) -> np.ndarray:
    """Grid cells from a to b (row, col), both included."""
    n = int(max(abs(b[0] - a[0]), abs(b[1] - a[1]))) + 1
    return np.round(np.linspace(a, b, n)).astype(np.int64)


def _two_branch_points(link_m: float = 2.0, top_m: float = 1.71,
                       unseen_rc: tuple[int, int] | None = None) -> tuple[SkeletonGraph, int]:
    """A hand-built medial axis: the core (a turn node, clearance 1.55 m) joined by a 2 m
    edge of rising clearance to a second branch point (1.71 m), from which two 3.4 m wide
    corridors leave north and south (clearance falling to 1.2 m within a metre, then flat);
    and the core's own corridor west (1.2 m); ``link_m`` and ``top_m`` change the link's length
    and the branch point's clearance; ``unseen_rc``: a 0.5 m square of unexplored space
    centred on that cell. Returns the graph and the core's node id."""
    n = 260
    free = np.ones((n, n), bool)
    if unseen_rc is not None:
        free[unseen_rc[0] - 5:unseen_rc[0] + 5, unseen_rc[1] - 5:unseen_rc[1] + 5] = False
    occupied = np.zeros((n, n), bool)
    clearance = np.full((n, n), 1.2)
    core, junction = (130, 60), (130, 60 + int(round(link_m / RES)))
    graph = SkeletonGraph(free, occupied, occupied.copy(), clearance, RES)
    rows, cols = np.indices((n, n))
    graph.nearest_obstacle = (rows - 24, cols)
    edges = {"link": _line(core, junction), "west": _line(core, (130, 5)),
             "north": _line(junction, (250, junction[1])), "south": _line(junction, (10, junction[1]))}
    for name, path in edges.items():
        if name == "link":
            clearance[path[:, 0], path[:, 1]] = np.linspace(1.55, top_m, len(path))
        elif name != "west":
            fall = np.clip(top_m - np.arange(len(path)) * RES * 0.6, 1.2, None)
            clearance[path[:, 0], path[:, 1]] = fall
    graph.nodes = {0: np.array(core, float), 1: np.array(junction, float), 2: np.array((130, 5), float),
                   3: np.array((250, junction[1]), float), 4: np.array((10, junction[1]), float)}
    graph.add_edge(0, 1, edges["link"])
    graph.add_edge(0, 2, edges["west"])
    graph.add_edge(1, 3, edges["north"])
    graph.add_edge(1, 4, edges["south"])
    return graph, 0


def test_no_constriction_inside_the_last_cells_skipped() -> None:
    clear = np.linspace(1.5, 1.7, 35)
    arc = np.arange(35) * RES
    config = GatewayConfig()
    assert first_constriction(clear, arc, 1.5, config, RES) == 34   # the edge's end, by the short window
    skip = int(1.7 / RES)
    assert first_constriction(clear, arc, 1.5, config, RES, 0, skip) is None


def test_an_edge_ending_at_a_second_branch_point_has_its_constriction_only_without_the_rule() -> None:
    graph, core = _two_branch_points()
    path = graph.path_from(0, core)
    _, old = _constriction(graph, core, path, 1, GatewayConfig())
    _, new = _constriction(graph, core, path, 1, GatewayConfig(through_junctions=True))
    # a gateway inside the branch point's own maximal disc (1.71 m): the edge's clearance only
    # stops rising there because the edge ends
    assert old is not None and (len(path) - 1 - old) * RES < 1.71
    assert new is None               # none: the walk goes on through it


def test_the_corridors_beyond_a_second_branch_point_get_their_own_gateways() -> None:
    graph, core = _two_branch_points()
    frame = GridFrame((0.0, 0.0), RES)
    old = place_gateways(graph, core, frame, GatewayConfig())
    new = place_gateways(graph, core, frame, GatewayConfig(through_junctions=True))
    headings = sorted(round(math.degrees(g.outward_rad)) % 360 for g in new if g.edge != 1)
    # without the rule one gateway stands by the branch point for both corridors beyond it
    assert sum(1 for g in old if math.dist(g.point, frame.to_world(graph.nodes[1])) < 1.71) == 1
    assert not any(g.edge in (2, 3) for g in old)
    # with it, the north and south corridors each have one, at their mouths (where the
    # clearance has fallen to the corridor's 1.2 m half-width)
    beyond = [g for g in new if g.edge in (2, 3)]
    assert len(beyond) == 2, headings
    assert all(abs(g.clearance_m - 1.2) < 0.07 for g in beyond)


def _gw(x: float, y: float, heading_deg: float, half: float, opens: bool = True) -> Gateway:
    return Gateway((x, y), ((x, y + half), (x, y - half)), math.radians(heading_deg), half, opens, 0, 0)


def test_one_gateway_per_opening() -> None:
    # one corridor's mouth reached twice, 0.6 m and 34 degrees apart: the narrower kept
    a, b = _gw(15.0, 25.5, -169, 1.21), _gw(15.2, 26.1, -135, 1.50)
    assert one_per_opening([b, a]) == [a]
    # two corridors of a junction, 1.0 m and 46 degrees apart: both kept
    c, d = _gw(0.0, 0.0, 136, 1.5), _gw(0.7, 0.7, 90, 1.2)
    assert len(one_per_opening([c, d])) == 2
    # an opener is kept before a narrower gateway that opens none
    e, f = _gw(0.0, 0.0, 0, 1.0), _gw(0.2, 0.0, 10, 0.5, opens=False)
    assert one_per_opening([f, e]) == [e]


def _law(left_m: float, right_m: float, config: StarConfig) -> str:
    """The law leaving along +x from (0, 0) between walls ``left_m`` above and ``right_m`` below."""
    frame = GridFrame((-2.0, -5.0), RES)
    occ = np.zeros((200, 200), bool)
    for y in (left_m, -right_m):
        occ[int(round((y - frame.origin[1]) / RES - 0.5)), :] = True
    gw = Gateway((0.0, 0.0), ((0.0, left_m), (0.0, -right_m)), 0.0, min(left_m, right_m), True, 0, 0)
    return control_law(occ, frame, gw, 0.0, config)


def test_a_wide_corridor_read_off_its_axis_is_midline_with_the_rule() -> None:
    # a 3.7 m corridor read 1 m from its left wall: leftwall by the narrow band
    assert _law(1.0, 2.7, StarConfig(wide_band_m=WIDE)) == LEFTWALL
    assert _law(1.0, 2.7, StarConfig(wide_band_m=WIDE, wide_walls_midline=True)) == MIDLINE
    # a wall along an open hall (other wall 5 m off): leftwall either way
    assert _law(1.0, 5.0, StarConfig(wide_band_m=WIDE, wide_walls_midline=True)) == LEFTWALL
    # a comfort-band corridor: midline either way
    assert _law(1.0, 1.0, StarConfig(wide_band_m=WIDE, wide_walls_midline=True)) == MIDLINE


def test_a_branch_point_in_open_space_keeps_the_old_rule() -> None:
    # the same medial axis with the second branch point 2.6 m from every wall (a hall's, past
    # the wide band's 2.5 m): its disc is not skipped (develop random-office:3:3012's 7 m
    # hall went wrong with the rule there)
    graph, core = _two_branch_points(link_m=3.0, top_m=2.6)
    link = graph.path_from(0, core)
    _, old = _constriction(graph, core, link, 1, GatewayConfig())
    _, new = _constriction(graph, core, link, 1, GatewayConfig(through_junctions=True))
    assert old is not None and new == old
    # and at 2.4 m (a junction of corridors) the disc is skipped
    graph, core = _two_branch_points(link_m=3.0, top_m=2.4)
    link = graph.path_from(0, core)
    assert _constriction(graph, core, link, 1, GatewayConfig())[1] is not None
    assert _constriction(graph, core, link, 1, GatewayConfig(through_junctions=True))[1] is None


def _gateway_law(half_m: float, config: StarConfig) -> str:
    """The law leaving along +x from a gateway ``half_m`` wide (half-width) at (0, 0) into open
    space with one wall 2.2 m to its left (within the wide band, beyond the narrow one)."""
    frame = GridFrame((-2.0, -5.0), RES)
    occ = np.zeros((200, 200), bool)
    occ[int(round((2.2 - frame.origin[1]) / RES - 0.5)), :] = True
    gw = Gateway((0.0, 0.0), ((0.0, half_m), (0.0, -half_m)), 0.0, half_m, True, 0, 0)
    return control_law(occ, frame, gw, 0.0, config)


def test_the_wide_band_is_asked_only_beyond_a_wide_corridors_mouth() -> None:
    # session 14: ungated, the wide band names a comfort-band corridor's way into a hall by the
    # hall's wall 2.2 m off (and its inward projection deadend), and the stop test saw the hall
    # early (develop random-office:5:3004); gated at 1.35 m, a 2 m corridor's mouth keeps the
    # narrow band's none, a 3 m one is named by the wide band
    ungated = StarConfig(wide_band_m=WIDE)
    gated = StarConfig(wide_band_m=WIDE, wide_min_halfwidth_m=1.35)
    assert _gateway_law(1.0, StarConfig()) == "none"
    assert _gateway_law(1.0, ungated) == LEFTWALL
    assert _gateway_law(1.0, gated) == "none"
    assert _gateway_law(1.5, gated) == LEFTWALL


def test_a_core_in_open_space_keeps_the_old_gateways() -> None:
    # the wide junction of the tests above, its core moved into open space (2.6 m from every
    # wall: a hall's core, past JUNCTION_DISC_MAX_M): through_junctions changes nothing there
    graph, core = _two_branch_points()
    r, c = graph.nodes[core].astype(int)
    graph.clearance_m[r, c] = 2.6
    frame = GridFrame((0.0, 0.0), RES)
    old = place_gateways(graph, core, frame, GatewayConfig())
    new = place_gateways(graph, core, frame, GatewayConfig(through_junctions=True))
    assert [(g.point, g.edge) for g in new] == [(g.point, g.edge) for g in old]


def test_a_junction_bounded_by_unexplored_space_keeps_the_old_gateways() -> None:
    # session 15: unexplored space counts as wall, so a half-seen 7 m hall's clearance reads
    # below JUNCTION_DISC_MAX_M as a junction of corridors' does (develop random-office:6:3001,
    # 2.4 m to the unseen, seen from its corridor's mouth: read through, the robot stopped 3.8 m
    # early). The same medial axis with unexplored space 1.3 m from the core (inside its 1.55 m
    # disc) or from the second branch point keeps the old gateways; 2.5 m off, the walk stands.
    frame = GridFrame((0.0, 0.0), RES)
    for unseen in ((130 + 26, 60), (130 - 26, 100)):
        graph, core = _two_branch_points(unseen_rc=unseen)
        old = place_gateways(graph, core, frame, GatewayConfig())
        new = place_gateways(graph, core, frame, GatewayConfig(through_junctions=True))
        assert sorted((g.point, g.edge) for g in new) == sorted((g.point, g.edge) for g in old), unseen
    graph, core = _two_branch_points(unseen_rc=(130 + 50, 60))
    new = place_gateways(graph, core, frame, GatewayConfig(through_junctions=True))
    assert sum(1 for g in new if g.edge in (2, 3)) == 2
