"""Market-based target allocation and team coverage (bridge/market.py): the auction on
hand-made graphs, the paper's repeat coverage rate, and full coverage of graph worlds."""
from __future__ import annotations

from typing import NamedTuple

import pytest

from bridge.agents.auction import (
    Award,
    Target,
    dispersed_starts,
    explore_graph,
    graph_from_edges,
    path_to,
    repeat_coverage_rate,
    sequential_auction,
    shortest_paths,
)
from bridge.synthetic.acesgrid import aces_grid
from bridge.synthetic.gridoffice import office


class Corridor(NamedTuple):
    a: int
    b: int
    length: float


class World(NamedTuple):
    places: tuple
    corridors: tuple


def line(n: int, length: float = 1.0):
    """Places 0 - 1 - ... - n-1, unit corridors."""
    return graph_from_edges((k, k + 1, length) for k in range(n - 1))


#: A star: centre 0 with leaves 1, 2, 3, one metre each.
STAR = World((0, 0, 0, 0), (Corridor(0, 1, 1.0), Corridor(0, 2, 1.0), Corridor(0, 3, 1.0)))


# ------------------------------------------------------------ shortest paths
def test_shortest_paths_take_the_light_way_round():
    graph = graph_from_edges([("a", "b", 1.0), ("b", "c", 1.0), ("a", "c", 5.0), ("c", "d", 0.5)])
    dist, prev = shortest_paths(graph, "a")
    assert dist == {"a": 0.0, "b": 1.0, "c": 2.0, "d": 2.5}
    assert path_to(prev, "a", "d") == ["a", "b", "c", "d"]
    with pytest.raises(ValueError, match="not reachable"):
        path_to(prev, "a", "z")
    with pytest.raises(ValueError, match="length"):
        graph_from_edges([(0, 1, -1.0)])


# ------------------------------------------------------------------ auction
def test_each_target_goes_to_the_cheapest_robot():
    awards = sequential_auction(line(5), {"west": 0, "east": 4}, [3, 1])
    assert sorted(awards) == [Award("east", 3, 1.0, 3), Award("west", 1, 1.0, 1)]


def test_lowest_bid_first_and_ties_by_robot_then_target_order():
    """Line 0-1-2-3, robots at 0 and 2, targets 1 and 3. Bids: A->1 = 1, A->3 = 3, B->1 = 1,
    B->3 = 1: three bids tie at 1. Listed first wins the tie; its target leaves the round."""
    graph = line(4)
    assert sequential_auction(graph, {"A": 0, "B": 2}, [1, 3]) == [Award("A", 1, 1.0, 1), Award("B", 3, 1.0, 3)]
    assert sequential_auction(graph, {"B": 2, "A": 0}, [1, 3]) == [Award("B", 1, 1.0, 1), Award("A", 3, 3.0, 3)]


def test_one_target_per_robot_and_no_bid_on_unreachable_targets():
    graph = graph_from_edges([(0, 1, 1.0), (1, 2, 1.0), (7, 8, 1.0)])
    awards = sequential_auction(graph, {"r0": 0, "r1": 0, "r2": 0}, [1, 2, 8])
    assert [(a.robot, a.target) for a in awards] == [("r0", 1), ("r1", 2)]  # r2 left out, 8 unreachable
    assert sequential_auction(graph, {"r0": 0}, [1, 2]) == [Award("r0", 1, 1.0, 1)]


def test_targets_with_several_entries_bid_the_cheapest_entry():
    corridor = Target("c23", ((2, 4.0), (3, 4.0)))  # an untravelled corridor between 2 and 3
    awards = sequential_auction(line(4), {"r": 0}, [corridor])
    assert awards == [Award("r", "c23", 6.0, 2)]


def test_auction_rejects_unknown_robot_places_and_repeated_targets():
    with pytest.raises(ValueError, match="not a node"):
        sequential_auction(line(3), {"r": 9}, [1])
    with pytest.raises(ValueError, match="distinct"):
        sequential_auction(line(3), {"r": 0}, [1, 1])


# ---------------------------------------------------------------- metrics
def test_repeat_coverage_rate_is_the_papers_formula():
    assert repeat_coverage_rate(6, 4) == 50.0
    assert repeat_coverage_rate(3, 3) == 0.0
    with pytest.raises(ValueError, match="positive"):
        repeat_coverage_rate(1, 0)


def test_star_by_one_robot_by_hand():
    """0->1, back, 0->2, back, 0->3: 5 travels over 3 corridors, visits 0,1,0,2,0,3 of 4 places."""
    run = explore_graph(STAR, [0])
    assert run.routes == ((0, 1, 0, 2, 0, 3),)
    assert (run.time, run.travels, run.visits) == (5.0, 5, 6)
    assert run.node_repeat_rate == pytest.approx(50.0)
    assert run.segment_repeat_rate == pytest.approx(200.0 / 3.0)


def test_star_by_two_robots_from_the_same_start_by_hand():
    """Both at 0: A wins 0-1, B wins 0-2; at t = 1 both are idle, 0-3 costs each 2 (ties go to
    A), A goes 1->0->3. Visits: 0 twice at the start, 1, 2, 0, 3."""
    run = explore_graph(STAR, [0, 0])
    assert run.routes == ((0, 1, 0, 3), (0, 2))
    assert (run.time, run.travels, run.visits) == (3.0, 4, 6)
    assert run.node_repeat_rate == pytest.approx(50.0)
    assert run.segment_repeat_rate == pytest.approx(100.0 / 3.0)


def covered(world, run) -> set[int]:
    index = {frozenset((c.a, c.b)): i for i, c in enumerate(world.corridors)}
    return {index[frozenset(step)] for route in run.routes for step in zip(route, route[1:])}


@pytest.mark.parametrize("robots", [1, 2, 3, 4])
@pytest.mark.parametrize("spread", ["same", "dispersed"])
def test_every_corridor_is_covered(robots, spread):
    for world in (aces_grid(), office(4, 1)[0]):
        starts = [0] * robots if spread == "same" else dispersed_starts(world, robots)
        run = explore_graph(world, starts)
        assert covered(world, run) == set(range(len(world.corridors)))  # consecutive places share a corridor
        assert run.travels == sum(len(r) - 1 for r in run.routes) >= len(world.corridors)
        assert run.visits == run.travels + robots
        assert tuple(r[0] for r in run.routes) == tuple(starts)


def test_more_robots_cover_aces_sooner():
    world = aces_grid()
    times = [explore_graph(world, [0] * n).time for n in (1, 2, 4)]
    assert times[0] > times[1] > times[2]


def test_dispersed_starts_take_far_places_first():
    assert dispersed_starts(aces_grid(), 2) == [0, 8]  # opposite corners
    with pytest.raises(ValueError, match="robots"):
        dispersed_starts(aces_grid(), 10)


def test_unreachable_corridors_and_bad_worlds_are_reported():
    split = World((0, 0, 0, 0), (Corridor(0, 1, 1.0), Corridor(2, 3, 1.0)))
    with pytest.raises(ValueError, match="cannot be reached"):
        explore_graph(split, [0])
    with pytest.raises(ValueError, match="second corridor"):
        explore_graph(World((0, 0), (Corridor(0, 1, 1.0), Corridor(1, 0, 2.0))), [0])
    with pytest.raises(ValueError, match="start place"):
        explore_graph(STAR, [7])
