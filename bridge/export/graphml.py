"""``map.graphml``: the preferred map as a networkx multigraph in GraphML, for
graph tools (networkx, igraph, Gephi, yEd).

Nodes are places, named ``P<id>``, with ``x`` and ``y`` (metres, relaxed
layout), ``star`` (the control laws, clockwise, space separated), ``visits``
(space separated) and ``visit_count``. Each segment is one undirected edge
with the dstates at both ends (``dstate`` at ``from_place``, ``to_dstate``
at ``to_place``, the places in map.json's order of the segment) and ``path``
(``P0,D0``); two segments between the same places are two
edges (a multigraph).
"""
from __future__ import annotations

from typing import Any, Mapping

import networkx as nx

from bridge.export.common import place_name, place_positions, segment_path


def map_graph(data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]]) -> nx.MultiGraph:
    """The multigraph of a map.json dictionary (``positions``: metres per place)."""
    where = place_positions(data, positions)
    graph = nx.MultiGraph(num_places=data["num_places"], num_paths=data["num_paths"],
                          num_segments=data["num_segments"], unique=bool(data["unique"]))
    for place in data["places"]:
        p = place["id"]
        graph.add_node(place_name(p), x=where[p][0], y=where[p][1], star=" ".join(place["star"]),
                       visits=" ".join(str(v) for v in place["visits"]), visit_count=len(place["visits"]))
    for p, d, q, e in data["segments"]:
        path = segment_path(data, p, q)
        graph.add_edge(place_name(p), place_name(q), key=f"{place_name(p)}.{d}",
                       from_place=place_name(p), to_place=place_name(q), dstate=d, to_dstate=e,
                       path="" if path is None else f"{path[0]},{path[1]}")
    return graph


def write_graphml(path: str, data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]]) -> None:
    nx.write_graphml(map_graph(data, positions), path)
