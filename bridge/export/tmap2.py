"""``map.tmap2.yaml``: the preferred map as a topological map of ROS topological
navigation (LCAS ``topological_navigation``, format tmap2).

The format (``topological_navigation/config/tmap-schema.yaml`` there) is a
YAML mapping with ``meta`` (``last_updated``), ``metric_map``, ``name``,
``pointset`` and ``nodes``; each node is ``{meta: {map, node, pointset},
node: {name, parent_frame, pose, edges, properties, verts, ...}}`` and each
edge ``{edge_id, node, action, ...}``. Here a node is a place at its position
on the relaxed layout (metres, orientation identity: a place has no heading of
its own), with an octagon of ``verts`` as its influence zone; every segment
gives two edges, one each way, with the ``NavigateToPose`` action, the dstates
at both ends and the path in the edge's ``properties``. ``last_updated`` is a
fixed date so that the same run writes the same bytes.
"""
from __future__ import annotations

import math
from typing import Any, Mapping

import yaml

from bridge.export.common import place_name, place_positions, segment_path

LAST_UPDATED = "1970-01-01_00-00-00"   # fixed: the export is deterministic
ZONE_RADIUS_M = 0.75                   # influence zone of a node (octagon)


def _verts(radius: float) -> list[dict[str, float]]:
    return [{"x": round(radius * math.cos(math.pi / 8 + k * math.pi / 4), 6),
             "y": round(radius * math.sin(math.pi / 8 + k * math.pi / 4), 6)} for k in range(8)]


def _edge(a: int, b: int, d: int, e: int, path: list[int] | None, edge_id: str) -> dict[str, Any]:
    return {"edge_id": edge_id, "node": place_name(b), "action": "NavigateToPose",
            "action_type": "move_base_msgs/MoveBaseGoal", "config": [], "fail_policy": "fail",
            "fluid_navigation": True,
            "goal": {"target_pose": {"header": {"frame_id": "$node.parent_frame"}, "pose": "$node.pose"}},
            "recovery_behaviours_config": "", "restrictions_planning": "True", "restrictions_runtime": "True",
            "properties": {"leave_dstate": d, "arrive_dstate": e, "path": path}}


def _edges(data: Mapping[str, Any]) -> dict[int, list[dict[str, Any]]]:
    """Each place's outgoing edges: both directions of every segment, unique ids."""
    out: dict[int, list[dict[str, Any]]] = {p["id"]: [] for p in data["places"]}
    used: set[str] = set()
    for p, d, q, e in data["segments"]:
        path = segment_path(data, p, q)
        for a, da, b, db in ((p, d, q, e), (q, e, p, d)):
            edge_id = f"{place_name(a)}_{place_name(b)}"
            if edge_id in used:           # two segments between the same places
                edge_id = f"{edge_id}_d{da}"
            used.add(edge_id)
            out[a].append(_edge(a, b, da, db, path, edge_id))
            if a == b:                    # a loop segment is one edge
                break
    return out


def tmap2(data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]],
          name: str = "ssh_map", frame: str = "map") -> dict[str, Any]:
    """The tmap2 dictionary of a map.json dictionary (``positions``: metres per place)."""
    where = place_positions(data, positions)
    edges = _edges(data)
    nodes = []
    for place in data["places"]:
        p = place["id"]
        x, y = where[p]
        nodes.append({
            "meta": {"map": name, "node": place_name(p), "pointset": name},
            "node": {"name": place_name(p), "parent_frame": frame, "edges": edges[p],
                     "localise_by_topic": "",
                     "pose": {"position": {"x": round(x, 6), "y": round(y, 6), "z": 0.0},
                              "orientation": {"x": 0.0, "y": 0.0, "z": 0.0, "w": 1.0}},
                     "properties": {"xy_goal_tolerance": 0.3, "yaw_goal_tolerance": 6.28,
                                    "star": list(place["star"]), "visits": list(place["visits"])},
                     "restrictions_planning": "True", "restrictions_runtime": "True",
                     "verts": _verts(ZONE_RADIUS_M)}})
    return {"meta": {"last_updated": LAST_UPDATED}, "metric_map": name, "name": name, "pointset": name,
            "transformation": {"child": "topo_map", "parent": frame,
                               "rotation": {"w": 1.0, "x": 0.0, "y": 0.0, "z": 0.0},
                               "translation": {"x": 0.0, "y": 0.0, "z": 0.0}},
            "nodes": nodes}


def write_tmap2(path: str, data: Mapping[str, Any], positions: Mapping[int, tuple[float, float]],
                name: str = "ssh_map") -> None:
    """Write :func:`tmap2` as YAML (keys in the format's order, no anchors)."""

    class _NoAliases(yaml.SafeDumper):
        def ignore_aliases(self, _data) -> bool:
            return True

    with open(path, "w", encoding="utf-8") as handle:
        yaml.dump(tmap2(data, positions, name), handle, Dumper=_NoAliases, sort_keys=False,
                  default_flow_style=False)
