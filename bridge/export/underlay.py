"""What the viewer draws under a map: a simulated world's walls or a recorded
log's occupancy, with the robot's path, in the frame of the map's layout.

The relaxed layout puts the map's first place at the origin, in the first
trace's odometry frame; :func:`layout_in_frame` moves it to where that place's
centre was measured, so that the layout, the odometry path and (for a
simulated robot, whose odometry starts at its true pose) the world's walls
share one frame, up to the drift of the odometry.
"""
from __future__ import annotations

from typing import Mapping, Sequence

import cv2
import numpy as np

from bridge.export.viewer import Underlay
from perception.lpm import FREE, OCCUPIED

MAX_PATH_POINTS = 4000


def layout_in_frame(positions: Mapping[int, tuple[float, float]], anchor: int,
                    anchor_xy: tuple[float, float]) -> dict[int, tuple[float, float]]:
    """The layout shifted so that place ``anchor`` sits at ``anchor_xy`` (metres)."""
    ax, ay = positions[anchor]
    dx, dy = anchor_xy[0] - ax, anchor_xy[1] - ay
    return {p: (x + dx, y + dy) for p, (x, y) in positions.items()}


def thin(points: Sequence[Sequence[float]], limit: int = MAX_PATH_POINTS) -> list[tuple[float, float]]:
    """At most ``limit`` (x, y) points of a path, evenly spaced by index, last one kept."""
    pts = [(float(p[0]), float(p[1])) for p in points]
    if len(pts) <= limit:
        return pts
    step = -(-len(pts) // limit)
    return pts[::step] + ([pts[-1]] if (len(pts) - 1) % step else [])


def world_underlay(walls: np.ndarray, path: Sequence[Sequence[float]], label: str) -> Underlay:
    """A simulated world's walls ((N, 4) metres) and the robot's odometry path."""
    segs = [tuple(float(v) for v in w) for w in np.asarray(walls, dtype=float).reshape(-1, 4)]
    return Underlay(walls=segs, path=thin(path), label=label)


def grid_png(occupancy: np.ndarray) -> bytes:
    """PNG of an occupancy grid (row index growing with y): free white, occupied
    black, unknown grey; north up."""
    img = np.full(occupancy.shape, 190, dtype=np.uint8)
    img[occupancy == FREE] = 255
    img[occupancy == OCCUPIED] = 0
    ok, data = cv2.imencode(".png", img[::-1])
    if not ok:
        raise ValueError("could not encode the occupancy picture")
    return data.tobytes()


def log_underlay(grid, path: Sequence[Sequence[float]], label: str) -> Underlay:
    """A recorded log's whole-run occupancy grid (perception.runmap) and the laser's path."""
    occ = grid.occupancy()
    x0, y0 = grid.origin
    h, w = occ.shape
    res = grid.resolution
    return Underlay(image=grid_png(occ), extent=(x0, x0 + w * res, y0, y0 + h * res),
                    path=thin(path), label=label)
