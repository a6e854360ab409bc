"""Operations on boolean grid masks: keep or drop 8-connected pieces, fill small holes.

Used by perception.skeleton to clean the free space before its medial axis is
taken: clutter and unobserved pockets are filled, wall dashes dropped (sizes in
cells; the caller converts from metres).
"""
from __future__ import annotations

import math

import numpy as np
from scipy import ndimage


def keep_pieces(mask: np.ndarray, score: np.ndarray, at_least: float) -> np.ndarray:
    """``mask`` with only its 8-connected pieces whose cells' ``score`` sums to ``at_least``."""
    labels, n = ndimage.label(mask, structure=np.ones((3, 3), bool))
    if n == 0:
        return mask
    keep = np.bincount(labels.ravel(), weights=score.ravel().astype(float), minlength=n + 1) >= at_least
    keep[0] = False
    return keep[labels]


def drop_small(mask: np.ndarray, min_cells: int) -> np.ndarray:
    """``mask`` without its 8-connected pieces of fewer than ``min_cells`` cells."""
    return keep_pieces(mask, np.ones(mask.shape), min_cells)


def drop_along_walls(mask: np.ndarray, occupied: np.ndarray, max_cells: float) -> np.ndarray:
    """``mask`` without its 8-connected pieces that lie wholly within ``max_cells`` cells of an
    ``occupied`` cell (a wall seen in bits along its length, not an opening)."""
    return keep_pieces(mask, ndimage.distance_transform_edt(~occupied) > max_cells, 1)


def fill_holes(free: np.ndarray, occupied: np.ndarray, max_obstacle_cells: int,
                max_unknown_cells: int, box_sides: tuple[float, float] = (0.0, math.inf)) -> np.ndarray:
    """free with its enclosed holes filled: small clutter (holes holding an obstacle, at most
    max_obstacle_cells, whose obstacle cells spread within ``box_sides`` cells along both
    principal axes) and unobserved pockets (no obstacle, at most max_unknown_cells)."""
    labels, n = ndimage.label(~free)
    if n == 0:
        return free
    area = np.bincount(labels.ravel(), minlength=n + 1)
    has_obstacle = np.bincount(labels.ravel(), weights=occupied.ravel().astype(float), minlength=n + 1) > 0
    border = np.unique(np.concatenate([labels[0], labels[-1], labels[:, 0], labels[:, -1]]))
    clutter = area <= max_obstacle_cells
    if box_sides != (0.0, math.inf):
        minor, major = obstacle_spread(labels, occupied, n)
        clutter &= (minor >= box_sides[0]) & (major <= box_sides[1])
    fill = np.where(has_obstacle, clutter, area <= max_unknown_cells)
    fill[0] = False
    fill[border] = False
    return free | fill[labels]


def obstacle_spread(labels: np.ndarray, occupied: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Per label, the spread (cells) of its occupied cells along their minor and major
    principal axes: sqrt(12) standard deviations, a solid rectangle's sides (0 without cells)."""
    rows, cols = np.nonzero(occupied)
    lab = labels[rows, cols]
    count = np.maximum(np.bincount(lab, minlength=n + 1), 1).astype(float)

    def mean(values: np.ndarray) -> np.ndarray:
        return np.bincount(lab, weights=values, minlength=n + 1) / count

    r, c = rows.astype(float), cols.astype(float)
    mr, mc = mean(r), mean(c)
    vrr, vcc, vrc = mean(r * r) - mr ** 2, mean(c * c) - mc ** 2, mean(r * c) - mr * mc
    half_trace, root = (vrr + vcc) / 2, np.sqrt(np.maximum(((vrr - vcc) / 2) ** 2 + vrc ** 2, 0.0))
    spread = lambda var: np.sqrt(12.0 * np.maximum(var, 0.0))   # noqa: E731
    return spread(half_trace - root), spread(half_trace + root)
