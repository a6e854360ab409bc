"""Open space a dead-end star does not cover (issue 13, session 12):
:func:`perception.openspace.uncovered_open`.

Hand-drawn occupancy grids (rectangles of seen free space inside seen walls,
unknown beyond). A dead end's centre stands half its corridor's width from the
end wall; from it, a true dead end has walls within about that in every
direction but its corridor's, so no ray through space wider than a corridor
leaves it uncovered. A wide junction read as a dead end (its one outward dstate
back along the corridor it came by) has such rays along its other corridors.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from perception.grid_rays import GridFrame
from perception.lpm import FREE, OCCUPIED, UNKNOWN
from perception.openspace import OPEN_REACH_M, uncovered_open
from perception.skeleton import SkeletonConfig, free_space

RES = 0.05
SIZE_M = 16.0
FRAME = GridFrame((-SIZE_M / 2, -SIZE_M / 2), RES)
SOUTH = -math.pi / 2


def _grid(rects: list[tuple[float, float, float, float]]) -> np.ndarray:
    """Seen free rectangles (x0, y0, x1, y1 in metres), each ringed by a seen wall
    0.1 m thick where no other rectangle's free space is; unknown elsewhere."""
    n = int(SIZE_M / RES)
    occ = np.full((n, n), UNKNOWN, np.uint8)

    def cells(x0, y0, x1, y1):
        return (slice(int(round((y0 - FRAME.origin[1]) / RES)), int(round((y1 - FRAME.origin[1]) / RES))),
                slice(int(round((x0 - FRAME.origin[0]) / RES)), int(round((x1 - FRAME.origin[0]) / RES))))
    for x0, y0, x1, y1 in rects:
        occ[cells(x0 - 0.1, y0 - 0.1, x1 + 0.1, y1 + 0.1)] = OCCUPIED
    for x0, y0, x1, y1 in rects:
        occ[cells(x0, y0, x1, y1)] = FREE
    return occ


def _open(rects, centre, covered=(SOUTH,)) -> list:
    free, _, _, _ = free_space(_grid(rects), RES, SkeletonConfig())
    return uncovered_open(free, FRAME, centre, list(covered))


@pytest.mark.parametrize("width_m", [1.6, 2.4, 4.0])
def test_a_true_dead_end_sees_no_uncovered_open_space(width_m: float) -> None:
    # a corridor running south from its end wall at y = 0; the centre half a width from it
    half = width_m / 2
    assert _open([(-half, -7.5, half, 0.0)], (0.0, -half)) == []


def test_a_door_and_a_room_opposite_a_dead_end_are_no_open_space() -> None:
    # a 2.0 m corridor's dead end with a 0.9 m door in its end wall into a 4 x 4 m room
    rects = [(-1.0, -7.5, 1.0, 0.0), (-0.45, 0.0, 0.45, 0.2), (-2.0, 0.2, 2.0, 4.2)]
    assert _open(rects, (0.0, -1.0)) == []


def test_a_dead_end_with_a_comfort_band_corridor_beside_it_sees_none() -> None:
    # a 2.4 m corridor's end with a 2.4 m corridor leaving sideways (a corner read as a dead end
    # would be a narrow-corridor misreading: not what this check is for; its width stays below)
    rects = [(-1.2, -7.5, 1.2, 0.0), (1.2, -2.4, 7.5, 0.0)]
    assert _open(rects, (0.0, -1.2)) == []


def test_a_wide_junction_read_as_a_dead_end_sees_its_other_corridors() -> None:
    # a T of 3.5 m corridors: the robot came up the south arm; east and west arms are open
    rects = [(-1.75, -7.5, 1.75, 0.0), (-7.5, 0.0, 7.5, 3.5)]
    found = _open(rects, (0.0, 1.75))
    headings = [math.degrees(d.heading_rad) for d in found]
    assert any(abs(h) < 10 for h in headings)            # east
    assert any(abs(abs(h) - 180) < 10 for h in headings)  # west
    assert all(d.reach_m >= OPEN_REACH_M for d in found)


def test_a_covered_direction_is_not_reported() -> None:
    rects = [(-1.75, -7.5, 1.75, 0.0), (-7.5, 0.0, 7.5, 3.5)]
    found = _open(rects, (0.0, 1.75), covered=(SOUTH, 0.0, math.pi))
    assert found == []


@pytest.mark.parametrize("side_m,offset_m", [(7.0, 0.0), (8.0, 0.0), (7.0, 1.0)])
def test_a_hall_entered_by_one_corridor_is_a_dead_end_that_sees_no_open_space(side_m: float,
                                                                               offset_m: float) -> None:
    # a 2 m corridor from the south into a square hall (the random offices' 7 m, the wild
    # offices' largest 8 m): its own space is wide, but bounded within OPEN_REACH_M
    half = side_m / 2
    rects = [(-1.0, -7.5, 1.0, -half), (-half, -half, half, half)]
    assert _open(rects, (offset_m, offset_m)) == []
