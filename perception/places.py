"""Place detection from the LPM alone: junctions, dead ends and sharp turns of the medial axis.

A place neighbourhood (Beeson et al., section 4.1) is a region bounded by
gateways where the path structure is not a plain corridor: a junction of
three or more path fragments, a dead end, or a sharp turn.  Candidate cores
are read off the skeleton graph (perception.skeleton); the star at a core
(perception.star) confirms it: a core whose star is a single fragment
running straight through is no place.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.grid_rays import GridFrame, ray_to_obstacle, touches_unknown
from perception.skeleton import SkeletonGraph


class PlaceCoreConfig(NamedTuple):
    """turn_deg: an edge turning more than this (over turn_window_m either side) holds a turn place.
    min_arm_m: both sides of a turn must be at least this long.
    deadend_ahead: how an end of the medial axis is told to be a dead end (a wall seen) rather
        than a corridor running into unexplored space. False (the old rule): no frontier within
        about the corridor's width of the end node, in any direction. True: the rays fanned out
        ahead of the end (``deadend_fan_deg`` either side of the axis' outward direction) end at
        walls that were seen, in at least ``deadend_seen_share`` of them; unexplored space beside
        the end (a smeared side wall, the unknown behind a side wall) then does not hide a dead
        end whose end wall the robot faced.
    turn_window_per_width: the turn is measured over at least this many corridor widths either
        side of the bend (the width: twice the edge's median clearance), never less than
        turn_window_m. Why: the medial axis rounds a corner over about the corridor's width, so
        a fixed window under-measures a turn in a wide corridor (hand-drawn 63-degree corners:
        55 degrees measured over 1.2 m in a 1.2 m corridor, 44 in a 4 m one; over one width,
        55-56 in both). 0: the fixed window (the old rule).
    deadend_plateau_ratio: a dead end's core is moved from the end of the medial axis out along
        its edge to the first cell whose clearance is at least this share of the largest
        clearance over the next ``deadend_plateau_m`` (where the clearance stops rising: the
        largest disc that touches the end wall). Why: a wide corridor ending at a wall that is
        not square to it has its medial axis end in the acute corner (the branch into the other
        corner is pruned as a spur), where the clearance is the skeleton's 0.25 m minimum and
        no gateway opens (develop ``wild-office:3:3004``'s start: a 3.5 m corridor, no place).
        A square end's axis ends where the clearance has already stopped rising: not moved.
        0: not moved (the old rule).
    """

    turn_deg: float = 50.0
    turn_window_m: float = 1.2
    min_arm_m: float = 1.0
    deadend_ahead: bool = False
    deadend_fan_deg: float = 45.0
    deadend_seen_share: float = 0.75
    turn_window_per_width: float = 0.0
    deadend_plateau_ratio: float = 0.0
    deadend_plateau_m: float = 1.0


class PlaceCore(NamedTuple):
    node: int
    xy: tuple[float, float]
    kind: str  # junction | deadend | turn


def split_sharp_turns(graph: SkeletonGraph, config: PlaceCoreConfig = PlaceCoreConfig()) -> list[int]:
    """Insert a node at the sharpest bend of every edge that turns by more than turn_deg; returns them."""
    arm = int(config.min_arm_m / graph.resolution)
    new_nodes = []
    for eid in list(graph.edges):
        e = graph.edges[eid]
        path = e.path
        n = len(path)
        half = max(2, int(_turn_window_m(graph, path, config) / graph.resolution))
        if n < 2 * max(half, arm) + 1:
            continue
        idx = np.arange(half, n - half)
        back = path[idx] - path[idx - half]
        fwd = path[idx + half] - path[idx]
        turn = np.abs(np.arctan2(back[:, 0] * fwd[:, 1] - back[:, 1] * fwd[:, 0],
                                 (back * fwd).sum(axis=1)))
        k = int(np.argmax(turn))
        if turn[k] < math.radians(config.turn_deg):
            continue
        i = int(idx[k])
        node = max(graph.nodes) + 1 if graph.nodes else 1
        graph.nodes[node] = path[i].astype(float)
        del graph.edges[eid]
        graph.add_edge(e.a, node, path[:i + 1])
        graph.add_edge(node, e.b, path[i:])
        new_nodes.append(node)
    return new_nodes


def _turn_window_m(graph: SkeletonGraph, path: np.ndarray, config: PlaceCoreConfig) -> float:
    """Metres either side of a bend over which an edge's turn is measured: ``turn_window_m``,
    or ``turn_window_per_width`` corridor widths (twice the median clearance along ``path``)
    when that is longer (see PlaceCoreConfig)."""
    if config.turn_window_per_width <= 0 or len(path) == 0:
        return config.turn_window_m
    rc = np.round(path).astype(int)
    width = 2.0 * float(np.median(graph.clearance_m[rc[:, 0], rc[:, 1]]))
    return max(config.turn_window_m, config.turn_window_per_width * width)


def _to_plateau(graph: SkeletonGraph, node: int, config: PlaceCoreConfig) -> None:
    """Move the end node ``node`` out along its edge to where the clearance stops rising
    (``PlaceCoreConfig.deadend_plateau_ratio``), dropping the cells before it."""
    (eid,) = graph.incident(node)
    path = graph.path_from(eid, node)
    clear = graph.clearance_m[path[:, 0], path[:, 1]]
    window = max(1, int(config.deadend_plateau_m / graph.resolution))
    k = next((k for k in range(len(path) - 1)
              if clear[k] >= config.deadend_plateau_ratio * float(clear[k:k + window].max())), 0)
    if k == 0:
        return
    other = graph.other_end(eid, node)
    del graph.edges[eid]
    graph.nodes[node] = path[k].astype(float)
    graph.add_edge(node, other, path[k:])


def _dead_end(graph: SkeletonGraph, node: int, config: PlaceCoreConfig) -> bool:
    """Whether the end node ``node`` of the medial axis ends at a seen wall (see PlaceCoreConfig)."""
    rc = np.round(graph.nodes[node]).astype(int)
    clearance = max(graph.node_clearance(node), 0.5)
    if not config.deadend_ahead:
        return not touches_unknown(graph, rc, clearance)
    return wall_seen_ahead(graph, node, config.deadend_fan_deg, config.deadend_seen_share)


def wall_seen_ahead(graph: SkeletonGraph, node: int, fan_deg: float = 45.0, share: float = 0.75) -> bool:
    """Do the rays from end node ``node``, fanned ``fan_deg`` either side of the direction in which
    its edge leaves it outward, end at walls that were seen (an occupied cell within two cells of
    where the ray is blocked), at least ``share`` of them? Rays that leave the grid or stop at
    unexplored space count against."""
    (eid,) = graph.incident(node)
    path = graph.path_from(eid, node)
    back = path[min(len(path) - 1, max(2, int(0.5 / graph.resolution)))]
    here = graph.nodes[node]
    outward = math.atan2(float(here[0] - back[0]), float(here[1] - back[1]))
    reach = 3.0 * max(graph.node_clearance(node), 0.5) / graph.resolution + 4
    h, w = graph.free.shape
    seen = 0
    angles = np.linspace(-math.radians(fan_deg), math.radians(fan_deg), 9)
    for a in angles:
        end, blocked = ray_to_obstacle(graph.blocked, here, outward + float(a), reach)
        r, c = int(end[0]), int(end[1])
        if blocked and 0 < r < h - 1 and 0 < c < w - 1:
            seen += bool(graph.occupied[max(0, r - 2):r + 3, max(0, c - 2):c + 3].any())
    return seen >= share * len(angles)


def find_place_cores(graph: SkeletonGraph, frame: GridFrame,
                     config: PlaceCoreConfig = PlaceCoreConfig()) -> list[PlaceCore]:
    """Junction nodes, dead-end nodes (the corridor ends at a wall, not in unexplored space)
    and sharp-turn nodes of the graph (turn nodes are inserted into the graph)."""
    cores = []
    for node in sorted(graph.nodes):
        deg = graph.degree(node)
        if deg >= 3:
            cores.append(PlaceCore(node, frame.to_world(graph.nodes[node]), "junction"))
        elif deg == 1 and _dead_end(graph, node, config):
            if config.deadend_plateau_ratio > 0:
                _to_plateau(graph, node, config)
            cores.append(PlaceCore(node, frame.to_world(graph.nodes[node]), "deadend"))
    for node in split_sharp_turns(graph, config):
        cores.append(PlaceCore(node, frame.to_world(graph.nodes[node]), "turn"))
    return cores
