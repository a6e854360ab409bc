"""Building blocks of corridor worlds: straight corridors as free rectangles,
side openings (doors, alcoves, rooms), networks of corridors between places.

The free space of a corridor world is a union of convex polygons; its walls
are the boundary of that union (:func:`sim.geometry.union_boundary`); its
ground truth follows from the place graph and the walls
(:func:`sim.truth.truth_from_graph`). Used by :mod:`sim.worlds` (built-in and
random offices) and :mod:`sim.wildoffice`.
"""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from .geometry import Pose, rectangle, union_boundary
from .truth import truth_from_graph
from .world import World


def corridor(a: Sequence[float], b: Sequence[float], width: float, extend: float | None = None) -> np.ndarray:
    """The free rectangle of a straight corridor from a to b, extended past both ends."""
    ax, ay = a
    bx, by = b
    L = math.hypot(bx - ax, by - ay)
    ux, uy = (bx - ax) / L, (by - ay) / L
    nx, ny = -uy, ux
    e = width / 2 if extend is None else extend
    h = width / 2
    p0 = (ax - e * ux, ay - e * uy)
    p1 = (bx + e * ux, by + e * uy)
    return np.array([[p0[0] - h * nx, p0[1] - h * ny], [p1[0] - h * nx, p1[1] - h * ny],
                     [p1[0] + h * nx, p1[1] + h * ny], [p0[0] + h * nx, p0[1] + h * ny]])


def side_room(x: float, y: float, axis: str, side: int, half_width: float, opening: float, depth: float,
              room: tuple[float, float] | None = None, overlap: float = 0.05) -> list[np.ndarray]:
    """A recess in the wall of a corridor: an opening ``opening`` m wide and
    ``depth`` m deep on ``side`` (+1/-1 along the normal axis) of a corridor
    along ``axis`` ("x" or "y") whose centre line passes (x, y) and whose
    half-width is ``half_width``; optionally a room (width along, depth across)
    behind it."""
    polys = []
    w0 = half_width - overlap
    w1 = half_width + depth
    if axis == "x":
        polys.append(rectangle(x - opening / 2, y + side * w0, x + opening / 2, y + side * w1))
        if room:
            rw, rd = room
            polys.append(rectangle(x - rw / 2, y + side * (w1 - overlap), x + rw / 2, y + side * (w1 + rd)))
    else:
        polys.append(rectangle(x + side * w0, y - opening / 2, x + side * w1, y + opening / 2))
        if room:
            rw, rd = room
            polys.append(rectangle(x + side * (w1 - overlap), y - rw / 2, x + side * (w1 + rd), y + rw / 2))
    return polys


def network_world(name: str, nodes: Sequence[tuple[float, float]], edges: Sequence[tuple[int, int]],
                  widths: float | Sequence[float] = 2.0, extras: Sequence[np.ndarray] = (),
                  start: Pose | None = None) -> World:
    """A world of straight corridors between places, with extra free polygons."""
    if isinstance(widths, (int, float)):
        widths = [float(widths)] * len(edges)
    polys = [corridor(nodes[a], nodes[b], w) for (a, b), w in zip(edges, widths)]
    polys.extend(extras)
    walls = union_boundary(polys)
    truth = truth_from_graph(walls, nodes, edges)
    if start is None:
        (ax, ay), (bx, by) = nodes[edges[0][0]], nodes[edges[0][1]]
        start = Pose(ax, ay, math.atan2(by - ay, bx - ax))
    return World(name, walls, start, truth)


def grid_edges(rows: int, cols: int) -> list[tuple[int, int]]:
    edges = []
    for r in range(rows):
        for c in range(cols):
            i = r * cols + c
            if c + 1 < cols:
                edges.append((i, i + 1))
            if r + 1 < rows:
                edges.append((i, i + cols))
    return edges


def tree_and_loops(size: int, rng) -> list[tuple[int, int]]:
    """Edges of a ``size`` x ``size`` lattice (nodes row by row): a random
    spanning tree (the lattice edges shuffled by ``rng``, a ``random.Random``,
    then joined by union-find) and a third of the other edges (loops)."""
    cand = grid_edges(size, size)
    rng.shuffle(cand)
    parent = list(range(size * size))

    def find(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    chosen, rest = [], []
    for a, b in cand:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[ra] = rb
            chosen.append((a, b))
        else:
            rest.append((a, b))
    return chosen + rest[: max(1, len(rest) // 3)]


def boxes_within(p: np.ndarray, q: np.ndarray, margin: float) -> bool:
    """Whether the bounding boxes of two polygons come within ``margin``."""
    return not (p[:, 0].max() + margin < q[:, 0].min() or q[:, 0].max() + margin < p[:, 0].min()
                or p[:, 1].max() + margin < q[:, 1].min() or q[:, 1].max() + margin < p[:, 1].min())
