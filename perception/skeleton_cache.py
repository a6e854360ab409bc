"""The medial-axis graph of perception.skeleton, with its look-ups cached.

``SkeletonGraph.incident`` scans every edge and ``edge_length_m`` sums a path
each time they are asked; pruning and clustering ask them for every edge over
and over, so on the cluttered grids of a real log (hundreds of edges before
pruning) the graph costs most of a place search (perception.passes asks it
every half metre).  Here the edge table keeps a node-to-edges index up to
date as edges are added, replaced and removed, and remembers each edge's
length until that edge changes.  The answers, and their order, are those of
perception.skeleton (the index is built by the same walk over the edges), so
the graph built is the same graph.
"""
from __future__ import annotations

import numpy as np

from perception.skeleton import SkeletonConfig, SkeletonGraph, build_skeleton_graph


class _Edges(dict):
    """A dict of edges that keeps, as it changes, each node's edges and each edge's
    place in the dict's order (so that incident() lists them as a walk over the dict
    would), and forgets an edge's length when the edge changes."""

    def __init__(self):
        super().__init__()
        self.position: dict[int, int] = {}
        self.at: dict[int, list[int]] = {}
        self.length: dict[int, float] = {}
        self._count = 0

    def _unlink(self, key) -> None:
        old = dict.__getitem__(self, key)
        self.at[old.a].remove(key)
        self.at[old.b].remove(key)
        self.length.pop(key, None)

    def __setitem__(self, key, edge):
        if key in self:
            self._unlink(key)
        else:
            self.position[key] = self._count
            self._count += 1
        super().__setitem__(key, edge)
        self.at.setdefault(edge.a, []).append(key)
        self.at.setdefault(edge.b, []).append(key)

    def __delitem__(self, key):
        self._unlink(key)
        del self.position[key]
        super().__delitem__(key)

    def pop(self, key, *default):
        if key not in self:
            if default:
                return default[0]
            raise KeyError(key)
        edge = dict.__getitem__(self, key)
        del self[key]
        return edge


class CachedSkeletonGraph(SkeletonGraph):
    """SkeletonGraph whose incident edges and edge lengths are kept up to date, not searched."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.edges = _Edges()

    def incident(self, node: int) -> list[int]:
        return sorted(self.edges.at.get(node, ()), key=self.edges.position.__getitem__)

    def edge_length_m(self, eid: int) -> float:
        got = self.edges.length.get(eid)
        if got is None:
            got = self.edges.length[eid] = super().edge_length_m(eid)
        return got


def build_cached_skeleton_graph(occupancy: np.ndarray, resolution: float,
                                config: SkeletonConfig = SkeletonConfig()) -> SkeletonGraph:
    """perception.skeleton.build_skeleton_graph, on a CachedSkeletonGraph."""
    return build_skeleton_graph(occupancy, resolution, config, graph_class=CachedSkeletonGraph)
