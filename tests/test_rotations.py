"""One A1 star comparison (bridge/facts/rotations.py, issue 13 session 13):
the abducer's star sweep and the replay benchmarks' star agreement ask it."""
from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np

from benchmarks.bench_replay import same_star
from benchmarks.bench_revisits import a1_turn
from bridge.abduce.agreeing import star_rotations
from bridge.facts.rotations import a1_rotations, star_triples
from perception.grid_rays import first_outside, ray_cells


def _turn(a: float, b: float) -> float:
    return 180 - abs(abs(a - b) % 360 - 180)


# A place read clockwise: (law, reverse, heading in degrees)
T = [("midline", None, 90), ("deadend", None, 0), ("rightwall", None, -90)]


def test_the_rotations_are_a1s() -> None:
    assert a1_rotations(T, T) == [0]
    shifted = T[1:] + T[:1]
    assert a1_rotations(shifted, T) == [1]                    # t's dstate I is p's I+1
    assert a1_rotations(T, [("none", None, 90)] + T[1:]) == []
    assert a1_rotations(T, T[:2]) == [] and a1_rotations([], []) == []
    # a radial angle 40 degrees off is refused only when headings are compared
    bent = [("midline", None, 90), ("deadend", None, 0), ("rightwall", None, -130)]
    assert a1_rotations(T, bent) == [0]
    assert a1_rotations(T, bent, turn=_turn, tol=30) == []
    assert a1_rotations(T, [("midline", None, None)] + bent[1:], turn=_turn, tol=30) == [0]   # unknown: kept
    # laws in one class when asked so
    walls = [("leftwall", None, 90)] + T[1:]
    assert a1_rotations(T, walls) == []
    assert a1_rotations(T, walls, same_law=lambda a, b: (a == "deadend") == (b == "deadend")) == [0]


def test_reverse_pairs_map_onto_reverse_pairs() -> None:
    corridor = [("midline", 1, 0), ("midline", 0, 180)]
    assert a1_rotations(corridor, corridor) == [0, 1]
    assert a1_rotations(corridor, [("midline", 0, 0), ("midline", 1, 180)]) == []


def _star(degrees: list[float], laws: list[str], reverse: list[int]):
    return SimpleNamespace(dstates=[SimpleNamespace(heading_rad=math.radians(h), law=law, reverse_index=r)
                                    for h, law, r in zip(degrees, laws, reverse)])


def test_the_three_callers_read_one_comparison() -> None:
    corner = _star([100, 10, -80, -170], ["deadend", "midline", "midline", "deadend"], [2, 3, 0, 1])
    turned = _star([-75, -165, 105, 15], ["midline", "deadend", "deadend", "midline"], [2, 3, 0, 1])
    assert star_triples(corner)[0] == ("deadend", 2, math.radians(100))
    assert same_star(corner, turned)                           # renumbered, 5 degrees apart
    assert round(a1_turn(corner, turned)) == 5
    walls = _star([100, 10, -80, -170], ["deadend", "leftwall", "midline", "deadend"], [2, 3, 0, 1])
    assert not same_star(corner, walls) and a1_turn(corner, walls) == 0   # M1: laws in one class
    facts = [(d.law, d.reverse_index, round(math.degrees(d.heading_rad))) for d in corner.dstates]
    later = [(d.law, d.reverse_index, round(math.degrees(d.heading_rad))) for d in turned.dstates]
    assert star_rotations(later, facts, 1, 30, 10) == [2]


def test_one_ray_walk_for_obstacles_and_open_space() -> None:
    grid = np.ones((5, 10), bool)
    grid[2, 6] = False
    assert first_outside(grid, (2.0, 0.0), 0.0, np.arange(0, 20) * 0.5) == 11       # 5.5 cells: (2, 6)
    assert first_outside(grid, (0.0, 0.0), 0.0, np.arange(0, 19) * 0.5) == 19       # row 0: all in
    assert first_outside(grid, (0.0, 0.0), 0.0, np.arange(0, 25) * 0.5) == 19       # 9.5 cells: col 10, off
    rows, cols = ray_cells(grid.shape, (0.0, 0.0), math.pi / 2, np.arange(0, 20) * 0.5)
    assert list(cols) == [0] * len(rows) and rows.max() == 4
