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

from perception.gateways import GridFrame, _touches_unknown
from perception.skeleton import SkeletonGraph


class PlaceCoreConfig(NamedTuple):
    """turn_deg: an edge turning more than this (over turn_window_m either side) holds a turn place.
    min_arm_m: both sides of a turn must be at least this long."""

    turn_deg: float = 50.0
    turn_window_m: float = 1.2
    min_arm_m: float = 1.0


class PlaceCore(NamedTuple):
    node: int
    xy: tuple[float, float]
    kind: str  # junction | deadend | turn


def split_sharp_turns(graph: SkeletonGraph, config: PlaceCoreConfig = PlaceCoreConfig()) -> list[int]:
    """Insert a node at the sharpest bend of every edge that turns by more than turn_deg; returns them."""
    half = max(2, int(config.turn_window_m / graph.resolution))
    arm = int(config.min_arm_m / graph.resolution)
    new_nodes = []
    for eid in list(graph.edges):
        e = graph.edges[eid]
        path = e.path
        n = len(path)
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


def find_place_cores(graph: SkeletonGraph, frame: GridFrame,
                     config: PlaceCoreConfig = PlaceCoreConfig()) -> list[PlaceCore]:
    """Junction nodes, dead-end nodes (the corridor ends at a wall, not in unexplored space)
    and sharp-turn nodes of the graph (turn nodes are inserted into the graph)."""
    cores = []
    for node in sorted(graph.nodes):
        deg = graph.degree(node)
        if deg >= 3:
            cores.append(PlaceCore(node, frame.to_world(graph.nodes[node]), "junction"))
        elif deg == 1 and not _touches_unknown(graph, np.round(graph.nodes[node]).astype(int),
                                                 max(graph.node_clearance(node), 0.5)):
            cores.append(PlaceCore(node, frame.to_world(graph.nodes[node]), "deadend"))
    for node in split_sharp_turns(graph, config):
        cores.append(PlaceCore(node, frame.to_world(graph.nodes[node]), "turn"))
    return cores
