"""Relax a 2-D pose graph by Gauss-Newton (issue 11, loop closure after scan matching).

Nodes are poses (x, y, theta); an edge (i, j, z, info) says pose j seen from pose i
is z (x, y, theta in i's frame), with diagonal information info (inverse variances).
The relaxed poses minimise the sum over edges of e' diag(info) e, where
e = relative(p_i, p_j) - z (its angle wrapped). The first pose is held fixed (the log's
frame). Each Gauss-Newton step linearises every edge at the current poses, solves
the sparse normal equations, and moves all poses; it stops when the step is tiny.

Deterministic (numpy and scipy.sparse). Metres and radians. Imports nothing from sim
or bridge.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.linalg import spsolve

from perception.angles import wrap_angle


class Edges(NamedTuple):
    """E edges as arrays: i, j (E, int), z (E x 3), info (E x 3, inverse variances)."""

    i: np.ndarray
    j: np.ndarray
    z: np.ndarray
    info: np.ndarray


def residuals(poses: np.ndarray, edges: Edges) -> np.ndarray:
    """e (E x 3): each edge's relative pose at ``poses`` minus its measurement."""
    pi, pj = poses[edges.i], poses[edges.j]
    c, s = np.cos(pi[:, 2]), np.sin(pi[:, 2])
    dx, dy = pj[:, 0] - pi[:, 0], pj[:, 1] - pi[:, 1]
    rel = np.column_stack((c * dx + s * dy, -s * dx + c * dy, wrap_angle(pj[:, 2] - pi[:, 2])))
    e = rel - edges.z
    e[:, 2] = wrap_angle(e[:, 2])
    return e


def chi2(poses: np.ndarray, edges: Edges) -> np.ndarray:
    """Each edge's weighted squared residual e' diag(info) e."""
    e = residuals(poses, edges)
    return (e * e * edges.info).sum(axis=1)


def jacobians(poses: np.ndarray, edges: Edges) -> tuple[np.ndarray, np.ndarray]:
    """d e / d p_i and d e / d p_j (E x 3 x 3) at ``poses``."""
    pi, pj = poses[edges.i], poses[edges.j]
    c, s = np.cos(pi[:, 2]), np.sin(pi[:, 2])
    dx, dy = pj[:, 0] - pi[:, 0], pj[:, 1] - pi[:, 1]
    n = len(edges.i)
    ai, aj = np.zeros((n, 3, 3)), np.zeros((n, 3, 3))
    ai[:, 0, 0], ai[:, 0, 1], ai[:, 0, 2] = -c, -s, -s * dx + c * dy
    ai[:, 1, 0], ai[:, 1, 1], ai[:, 1, 2] = s, -c, -c * dx - s * dy
    ai[:, 2, 2] = -1.0
    aj[:, 0, 0], aj[:, 0, 1] = c, s
    aj[:, 1, 0], aj[:, 1, 1] = -s, c
    aj[:, 2, 2] = 1.0
    return ai, aj


def normal_equations(poses: np.ndarray, edges: Edges):
    """The Gauss-Newton system H dx = -g over all poses (3N unknowns), sparse H."""
    e = residuals(poses, edges)
    ai, aj = jacobians(poses, edges)
    w = edges.info[:, :, None]                       # diag(info) @ A, row-wise
    blocks = {(0, 0): np.einsum("eki,ekj->eij", ai, w * ai), (0, 1): np.einsum("eki,ekj->eij", ai, w * aj),
              (1, 0): np.einsum("eki,ekj->eij", aj, w * ai), (1, 1): np.einsum("eki,ekj->eij", aj, w * aj)}
    node = (edges.i, edges.j)
    rows, cols, vals = [], [], []
    k = np.arange(3)
    for (a, b), blk in blocks.items():
        rows.append((3 * node[a][:, None, None] + k[None, :, None]).repeat(3, axis=2).ravel())
        cols.append((3 * node[b][:, None, None] + k[None, None, :]).repeat(3, axis=1).ravel())
        vals.append(blk.ravel())
    size = 3 * len(poses)
    hessian = coo_matrix((np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
                         shape=(size, size)).tocsr()
    we = edges.info * e
    g = np.zeros(size)
    np.add.at(g, (3 * edges.i[:, None] + k).ravel(), np.einsum("eki,ek->ei", ai, we).ravel())
    np.add.at(g, (3 * edges.j[:, None] + k).ravel(), np.einsum("eki,ek->ei", aj, we).ravel())
    return hessian, g


def relax(poses: np.ndarray, edges: Edges, iterations: int = 20, tol: float = 1e-6) -> np.ndarray:
    """The poses (N x 3) minimising the edges' weighted squared residuals, pose 0 fixed."""
    out = np.array(poses, dtype=float)
    if len(edges.i) == 0 or len(out) < 2:
        return out
    for _ in range(iterations):
        hessian, g = normal_equations(out, edges)
        delta = spsolve(hessian[3:, 3:].tocsc(), -g[3:]).reshape(-1, 3)   # pose 0 held: not an unknown
        out[1:] += delta
        out[:, 2] = wrap_angle(out[:, 2])
        if np.abs(delta).max() < tol:
            break
    return out
