"""Medial-axis graph of the free space of an occupancy grid.

The medial axis of the known-free cells (scikit-image ``skeletonize``, with
clearance from the Euclidean distance transform) is
turned into a graph: nodes are skeleton end points and junction clusters,
edges are the pixel chains between them.  Short spurs (branches into wall
corners and noise bumps) are pruned, nodes left with two edges are dissolved,
and junction nodes closer together than their clearance are merged into one
(junction clustering).  This is the "medial axis graph" of Beeson et al.,
section 4.2 and Figure 2(a).

Coordinates are grid cells (row, col); clearance is in metres, the distance
to the nearest blocked cell.  By default every cell that is not known free
is blocked: recorded logs see walls sparsely (a 180-degree laser, a scan
every half metre), so the unknown band between free space and an unseen wall
is where the wall is.  Frontiers (free next to unknown, or the grid border)
are kept apart so that a corridor running off the LPM is not a dead end.
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy import ndimage
from skimage.morphology import skeletonize

from perception.lpm import FREE, OCCUPIED
from perception.masks import drop_along_walls, drop_small, fill_holes


class SkeletonConfig(NamedTuple):
    """Parameters of the skeleton graph (metres).

    min_clearance_m: skeleton cells closer than this to an obstacle are dropped (too narrow to pass).
    obstacle_fill_m2: occupied blobs smaller than this inside free space are ignored (clutter, noise).
    obstacle_min_side_m, obstacle_max_side_m: and, beyond the noise-sized default, only when the
        blob is box-shaped: its occupied cells spread at least min and at most max metres along
        both of their principal axes (sqrt(12) standard deviations: a solid rectangle's sides).
        A wall seen from both sides (a room's front seen through its door) is a line, thinner
        than min however short: never filled (0 and inf: the area alone, the old rule).
    unknown_fill_m2: unobserved pockets enclosed by free space up to this size count as free.
    loop_min_m: skeleton loops shorter than this (around a pillar or a speck) are cut.
    spur_factor, spur_max_m, spur_min_m: a leaf edge is a spur when shorter than
        min(spur_factor * junction clearance, spur_max_m) + spur_min_m (the cap keeps the short
        arms of a wide open space such as an atrium).
    cluster_factor: two junctions closer than cluster_factor * their larger clearance are one junction.
    unknown_is_wall: unknown cells count as obstacles for clearance, gateway lines and laws.
    min_frontier_m: frontier pieces (8-connected) of fewer cells than this many metres of grid
        are no frontier: a gap of a few cells in a wall the scans met only at a grazing angle,
        which no path fragment could leave through (0: every piece counts, the old rule).
    frontier_wall_m: frontier pieces whose every cell lies within this many metres of a seen
        wall are no frontier either: a wall the scans met at a grazing angle, seen in bits, with
        unseen cells between the bits, however long the stretch (an opening a fragment leaves
        through is at least a gateway wide, its middle half that far from the walls; 0: off).
    """

    min_clearance_m: float = 0.25
    obstacle_fill_m2: float = 0.02
    obstacle_min_side_m: float = 0.0
    obstacle_max_side_m: float = math.inf
    unknown_fill_m2: float = 0.5
    loop_min_m: float = 4.0
    spur_factor: float = 1.5
    spur_min_m: float = 0.4
    spur_max_m: float = 2.0
    cluster_factor: float = 1.2
    unknown_is_wall: bool = True
    min_frontier_m: float = 0.0
    frontier_wall_m: float = 0.0


class Edge(NamedTuple):
    """A skeleton chain from node a to node b; path is (N, 2) int cells, from a's end to b's end."""

    a: int
    b: int
    path: np.ndarray


class SkeletonGraph:
    """Nodes (id -> (row, col) float position) and edges (id -> Edge) of the pruned medial axis."""

    def __init__(self, free: np.ndarray, occupied: np.ndarray, blocked: np.ndarray, clearance_m: np.ndarray,
                 resolution: float, min_frontier_m: float = 0.0, frontier_wall_m: float = 0.0):
        self.free = free
        self.occupied = occupied
        self.blocked = blocked
        self.clearance_m = clearance_m
        self.resolution = resolution
        # unexplored space, apart from the sliver right behind or beside a seen wall
        near_wall = ndimage.binary_dilation(occupied, structure=np.ones((5, 5), bool))
        unknown = ~free & ~occupied & ~near_wall
        border = np.zeros_like(free)
        border[[0, -1], :] = True
        border[:, [0, -1]] = True
        self.frontier = free & (ndimage.binary_dilation(unknown, structure=np.ones((3, 3), bool)) | border)
        if min_frontier_m > 0:
            self.frontier = drop_small(self.frontier, int(round(min_frontier_m / resolution)))
        if frontier_wall_m > 0:
            self.frontier = drop_along_walls(self.frontier, occupied, frontier_wall_m / resolution)
        self.nodes: dict[int, np.ndarray] = {}
        self.edges: dict[int, Edge] = {}
        self._next_edge = 0

    # ---- basic graph operations --------------------------------------
    def add_edge(self, a: int, b: int, path: np.ndarray) -> int:
        eid = self._next_edge
        self._next_edge += 1
        self.edges[eid] = Edge(a, b, np.asarray(path, dtype=np.int64))
        return eid

    def incident(self, node: int) -> list[int]:
        """Edge ids touching node (a self-loop appears twice)."""
        out = []
        for eid, e in self.edges.items():
            if e.a == node:
                out.append(eid)
            if e.b == node:
                out.append(eid)
        return out

    def degree(self, node: int) -> int:
        return len(self.incident(node))

    def edge_length_m(self, eid: int) -> float:
        p = self.edges[eid].path
        if len(p) < 2:
            return 0.0
        return float(np.hypot(*np.diff(p, axis=0).T).sum() * self.resolution)

    def node_clearance(self, node: int) -> float:
        r, c = np.round(self.nodes[node]).astype(int)
        return float(self.clearance_m[r, c])

    def path_from(self, eid: int, node: int) -> np.ndarray:
        """The edge's cells ordered starting at `node`'s end."""
        e = self.edges[eid]
        return e.path if e.a == node else e.path[::-1]

    def other_end(self, eid: int, node: int) -> int:
        e = self.edges[eid]
        return e.b if e.a == node else e.a

    def near_frontier(self, rc, clearance: float) -> bool:
        """Does a frontier (free space next to unexplored space, or the grid border) run within
        about the corridor's width of a cell?  Unknown space behind walls does not count."""
        r, c = int(round(float(rc[0]))), int(round(float(rc[1])))
        k = int(np.ceil(1.5 * max(clearance, 0.3) / self.resolution))
        window = (slice(max(0, r - k), r + k + 1), slice(max(0, c - k), c + k + 1))
        return int(self.frontier[window].sum()) >= max(3, int(0.3 / self.resolution))


_NEIGHBOURS = [(-1, -1), (-1, 0), (-1, 1), (0, -1), (0, 1), (1, -1), (1, 0), (1, 1)]


def free_space(occupancy: np.ndarray, resolution: float, config: SkeletonConfig = SkeletonConfig()):
    """(free mask with small obstacles filled, occupied mask, blocked mask, clearance in metres)."""
    if occupancy.ndim != 2:
        raise ValueError(f"occupancy grid must be 2-D, got shape {occupancy.shape}")
    # walls seen as dashes of hits: thicken by one cell so the dashes join into a line
    occupied = ndimage.binary_dilation(occupancy == OCCUPIED, structure=np.ones((3, 3), bool))
    # the fan of each scan already fills between beams; closing mends what is left
    free = ndimage.binary_closing(occupancy == FREE, structure=np.ones((3, 3), bool)) & ~occupied
    filled = fill_holes(free, occupied, int(config.obstacle_fill_m2 / resolution ** 2),
                         int(config.unknown_fill_m2 / resolution ** 2),
                         (config.obstacle_min_side_m / resolution, config.obstacle_max_side_m / resolution))
    occupied = occupied & ~(filled & ~free)
    free = filled
    blocked = ~free if config.unknown_is_wall else occupied
    dist, nearest = ndimage.distance_transform_edt(~blocked, return_indices=True)
    return free, occupied, blocked, (dist * resolution, nearest)


def build_skeleton_graph(occupancy: np.ndarray, resolution: float,
                         config: SkeletonConfig = SkeletonConfig(),
                         graph_class: type[SkeletonGraph] | None = None) -> SkeletonGraph:
    """Medial axis of the free space, as a pruned and clustered graph (see module docstring).
    ``graph_class``: a SkeletonGraph subclass to build (perception.skeleton_cache's keeps
    an edge index); the graph is the same."""
    free, occupied, blocked, (clearance, nearest) = free_space(occupancy, resolution, config)
    graph = (graph_class or SkeletonGraph)(free, occupied, blocked, clearance, resolution, config.min_frontier_m,
                                           config.frontier_wall_m)
    graph.nearest_obstacle = nearest  # (2, H, W): row and col of each cell's nearest blocked cell
    # the medial axis: the thinned free space (scikit-image skeletonize), with its clearance from the EDT
    skel = skeletonize(free) & (clearance >= config.min_clearance_m)
    _trace(graph, skel)
    prune_spurs(graph, config)
    cluster_junctions(graph, config)
    cut_small_loops(graph, config)
    prune_spurs(graph, config)
    return graph


def cut_small_loops(graph: SkeletonGraph, config: SkeletonConfig) -> None:
    """Remove self-loops and the longer of two parallel edges when the loop they close is short:
    a loop around a pillar or an unobserved speck is no path structure."""
    changed = True
    while changed:
        changed = False
        for eid in sorted(graph.edges, key=graph.edge_length_m, reverse=True):
            e = graph.edges[eid]
            if e.a == e.b:
                if graph.edge_length_m(eid) < config.loop_min_m:
                    del graph.edges[eid]
                    changed = True
                    break
                continue
            twins = [o for o in graph.edges if o != eid and {graph.edges[o].a, graph.edges[o].b} == {e.a, e.b}]
            if twins and graph.edge_length_m(eid) + min(graph.edge_length_m(o) for o in twins) < config.loop_min_m:
                del graph.edges[eid]
                changed = True
                break
    for node in list(graph.nodes):
        _remove_node_if_isolated(graph, node)
    dissolve_degree_two(graph)


def _trace(graph: SkeletonGraph, skel: np.ndarray) -> None:
    """Split the skeleton into node clusters (degree != 2 cells) and chains between them."""
    h, w = skel.shape
    padded = np.pad(skel, 1)
    deg = ndimage.convolve(padded.astype(np.int32), np.ones((3, 3), np.int32), mode="constant")[1:-1, 1:-1] - 1
    deg = np.where(skel, deg, 0)
    node_mask = skel & (deg != 2)
    labels, n_labels = ndimage.label(node_mask, structure=np.ones((3, 3)))
    if n_labels:
        idx = np.arange(1, n_labels + 1)
        centres = ndimage.center_of_mass(node_mask, labels, idx)
        for i, c in zip(idx, centres):
            graph.nodes[int(i)] = np.array(c, dtype=float)
    used = np.zeros_like(skel)
    rows, cols = np.nonzero(node_mask)
    for r0, c0 in zip(rows.tolist(), cols.tolist()):
        start_label = int(labels[r0, c0])
        for dr, dc in _NEIGHBOURS:
            r, c = r0 + dr, c0 + dc
            if not (0 <= r < h and 0 <= c < w) or not skel[r, c] or node_mask[r, c] or used[r, c]:
                continue
            path = [(r0, c0), (r, c)]
            used[r, c] = True
            prev = (r0, c0)
            end_label = None
            while end_label is None:
                cr, cc = path[-1]
                nxt = None
                for er, ec in _NEIGHBOURS:
                    qr, qc = cr + er, cc + ec
                    if not (0 <= qr < h and 0 <= qc < w) or not skel[qr, qc] or (qr, qc) == prev:
                        continue
                    if node_mask[qr, qc]:
                        if len(path) > 2 or labels[qr, qc] != start_label or (qr, qc) != (r0, c0):
                            end_label = int(labels[qr, qc])
                            path.append((qr, qc))
                            break
                        continue
                    if not used[qr, qc]:
                        nxt = (qr, qc)
                if end_label is not None:
                    break
                if nxt is None:
                    break  # chain ran into cells already traced (a cycle without nodes)
                used[nxt] = True
                prev = (cr, cc)
                path.append(nxt)
            if end_label is not None:
                graph.add_edge(start_label, end_label, np.array(path))


def _remove_node_if_isolated(graph: SkeletonGraph, node: int) -> None:
    if node in graph.nodes and graph.degree(node) == 0:
        del graph.nodes[node]


def dissolve_degree_two(graph: SkeletonGraph) -> None:
    """Join the two edges of every node of degree two into one edge."""
    changed = True
    while changed:
        changed = False
        for node in list(graph.nodes):
            inc = graph.incident(node)
            if len(inc) != 2 or inc[0] == inc[1]:
                continue
            e1, e2 = inc
            a = graph.other_end(e1, node)
            b = graph.other_end(e2, node)
            p1 = graph.path_from(e1, a)  # a ... node
            p2 = graph.path_from(e2, node)  # node ... b
            del graph.edges[e1], graph.edges[e2]
            del graph.nodes[node]
            graph.add_edge(a, b, np.concatenate([p1, p2[1:]]))
            changed = True


def prune_spurs(graph: SkeletonGraph, config: SkeletonConfig) -> None:
    """Remove leaf edges shorter than spur_factor * the clearance at their junction + spur_min_m.

    All spurs of one junction go at once, so the two short branches into the corners of a dead
    end both vanish and leave the junction as the corridor's end point."""
    changed = True
    while changed:
        changed = False
        spurs_at: dict[int, list[int]] = {}
        for eid in sorted(graph.edges):
            e = graph.edges[eid]
            if e.a == e.b:
                continue
            da, db = graph.degree(e.a), graph.degree(e.b)
            length = graph.edge_length_m(eid)
            if da == 1 and db == 1:
                if length < 2 * config.spur_min_m:  # an isolated stub, no more than a bump
                    del graph.edges[eid]
                    _remove_node_if_isolated(graph, e.a)
                    _remove_node_if_isolated(graph, e.b)
                    changed = True
                continue
            if da == 1 or db == 1:
                hub = e.b if da == 1 else e.a
                reach = min(config.spur_factor * graph.node_clearance(hub), config.spur_max_m)
                if graph.degree(hub) >= 3 and length < reach + config.spur_min_m:
                    spurs_at.setdefault(hub, []).append(eid)
        for hub, spurs in sorted(spurs_at.items()):
            if len(spurs) >= graph.degree(hub):
                spurs = sorted(spurs, key=graph.edge_length_m)[:-1]  # keep the longest: never empty a hub
            for eid in spurs:
                if eid in graph.edges:
                    e = graph.edges.pop(eid)
                    _remove_node_if_isolated(graph, e.a if e.b == hub else e.b)
                    changed = True
        if changed:
            dissolve_degree_two(graph)


def cluster_junctions(graph: SkeletonGraph, config: SkeletonConfig) -> None:
    """Merge junction pairs joined by an edge shorter than cluster_factor * their larger clearance."""
    changed = True
    while changed:
        changed = False
        for eid in sorted(graph.edges, key=graph.edge_length_m):
            e = graph.edges[eid]
            if e.a == e.b or graph.degree(e.a) < 3 or graph.degree(e.b) < 3:
                continue
            reach = config.cluster_factor * max(graph.node_clearance(e.a), graph.node_clearance(e.b))
            if graph.edge_length_m(eid) >= reach:
                continue
            keep, gone = (e.a, e.b) if graph.node_clearance(e.a) >= graph.node_clearance(e.b) else (e.b, e.a)
            inner = graph.path_from(eid, keep)  # keep ... gone
            del graph.edges[eid]
            for other in graph.incident(gone):
                if other not in graph.edges:
                    continue
                oe = graph.edges[other]
                a = keep if oe.a == gone else oe.a
                b = keep if oe.b == gone else oe.b
                path = oe.path
                if oe.a == gone:
                    path = np.concatenate([inner, path[1:]])
                if oe.b == gone:
                    path = np.concatenate([path, inner[::-1][1:]])
                graph.edges[other] = Edge(a, b, path)
            del graph.nodes[gone]
            changed = True
            break
    dissolve_degree_two(graph)
