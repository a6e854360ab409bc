"""Loop closure after scan matching (perception.scanmatch, step 6; issue 11).

The key scans form a pose graph, a chain of the matched steps; a key scan back
near an earlier one, after enough path, is matched against the earlier one's
map, and the match becomes a loop edge when confident; the graph is relaxed
(perception.posegraph). Deterministic. Imports nothing from sim or bridge.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.spatial import cKDTree

from perception.icp import LocalMap, MatchConfig, icp, inlier_share, prior_information, transform
from perception.posegraph import Edges, chi2, relax
from perception.poses import compose, relative

# --- step 6: loop closure ----------------------------------------------------------

def close_loops(out: np.ndarray, matched: np.ndarray, keys: dict, config: MatchConfig) -> np.ndarray:
    """The matched poses with their loops closed: the key scans form a pose graph (a chain
    of the matched steps); a key scan back near an earlier one, after enough path, is
    matched against the earlier one's map (a loop edge, kept when confident); the graph is
    relaxed (perception.posegraph), outlying loop edges dropped, and every scan follows its
    key scan. Repeated loop_rounds times: each relaxation brings further revisits near."""
    nodes = np.array(sorted(keys))
    chain = chain_edges(out[nodes], matched[nodes], config)
    graph = out[nodes].copy()
    loops = Edges(*(np.zeros(0, dtype=int),) * 2, np.zeros((0, 3)), np.zeros((0, 3)))
    for _ in range(config.loop_rounds):
        found = find_loops(graph, [keys[k] for k in nodes], loops, config)
        if len(found.i) == len(loops.i):
            break
        loops = found
        graph = relax(out[nodes], join(chain, loops))
        keep = chi2(graph, loops) <= config.loop_chi2
        if not keep.all():
            loops = Edges(*(a[keep] for a in loops))
            graph = relax(out[nodes], join(chain, loops))
    owner = nodes[np.searchsorted(nodes, np.arange(len(out)), side="right") - 1]
    where = np.searchsorted(nodes, owner)
    return np.array([compose(graph[w], relative(out[o], out[k]))
                     for k, (o, w) in enumerate(zip(owner, where))])


def join(a: Edges, b: Edges) -> Edges:
    return Edges(*(np.concatenate([x, y]) for x, y in zip(a, b)))


def chain_edges(keyposes: np.ndarray, matched: np.ndarray, config: MatchConfig) -> Edges:
    """The edges between consecutive key scans: the matched step, with the odometry prior's
    spread (chain_scale of it where the scan was matched)."""
    z = np.array([relative(a, b) for a, b in zip(keyposes[:-1], keyposes[1:])]).reshape(-1, 3)
    info = np.array([prior_information(step, config) for step in z]).reshape(-1, 3)
    info[matched[1:]] /= config.chain_scale ** 2
    idx = np.arange(len(z))
    return Edges(idx, idx + 1, z, info)


def find_loops(graph: np.ndarray, frames: list, loops: Edges, config: MatchConfig) -> Edges:
    """The loop edges: ``loops`` plus, every loop_spacing_m of path, the key scan matched
    against the map of the nearest earlier key scan within loop_radius_m and at least
    loop_min_path_m of path back (its map: the key scans around it), when confident."""
    path = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(graph[:, :2], axis=0).T))])
    tree = cKDTree(graph[:, :2])
    has = set(loops.j.tolist())
    found = [tuple(a) for a in zip(*loops)]
    tried = -np.inf
    for b in range(len(graph)):
        if path[b] - tried < config.loop_spacing_m or b in has:
            continue
        near = [j for j in tree.query_ball_point(graph[b, :2], config.loop_radius_m)
                if path[b] - path[j] >= config.loop_min_path_m]
        if not near:
            continue
        tried = path[b]
        j = min(near, key=lambda c: (np.hypot(*(graph[c, :2] - graph[b, :2])), c))
        edge = loop_match(graph, frames, j, b, path, config)
        if edge is not None:
            found.append((j, b, edge, np.array([config.loop_sigma_m ** -2, config.loop_sigma_m ** -2,
                                                math.radians(config.loop_sigma_deg) ** -2])))
    found.sort(key=lambda e: (e[1], e[0]))
    if not found:
        return loops
    i, j, z, info = zip(*found)
    return Edges(np.array(i), np.array(j), np.array(z), np.array(info))


def loop_match(graph: np.ndarray, frames: list, j: int, b: int, path: np.ndarray,
               config: MatchConfig) -> np.ndarray | None:
    """Key scan b matched against the map of the key scans around j (at most
    map_keyframes, all loop_min_path_m of path before b): b's pose in j's frame, or None
    when the match is not confident (too few beam ends agree, or it moved too far)."""
    half = config.map_keyframes // 2
    around = [c for c in range(max(0, j - half), min(len(graph), j + half + 1))
              if path[b] - path[c] >= config.loop_min_path_m]
    local = LocalMap(config)
    local.fill([(*frames[c], graph[c]) for c in around])
    points = frames[b][0]
    if local.tree is None or len(points) < 10:
        return None
    info = np.array([config.loop_prior_m ** -2, config.loop_prior_m ** -2, math.radians(config.loop_prior_deg) ** -2])
    pose = icp(points, local, graph[b], info, config._replace(pair_m=config.loop_pair_m))
    if (math.hypot(*(pose[:2] - graph[b, :2])) > config.loop_radius_m
            or inlier_share(points, local, pose, config) < config.loop_min_inliers
            or constraint(points, local, pose, config) < config.loop_min_constraint):
        return None
    return relative(graph[j], pose)


def constraint(points: np.ndarray, local: LocalMap, pose: np.ndarray, config: MatchConfig) -> float:
    """How well the walls met at ``pose`` fix a position in every direction: the smaller
    eigenvalue of the mean n n' of the inliers' map normals (0: all walls parallel, a
    corridor that lets the match slide along it; 0.5: walls both ways alike)."""
    dist, idx = local.tree.query(transform(points, pose), distance_upper_bound=config.inlier_m)
    n = local.normals[idx[np.isfinite(dist)]]
    if len(n) < 3:
        return 0.0
    return float(np.linalg.eigvalsh(n.T @ n / len(n))[0])
