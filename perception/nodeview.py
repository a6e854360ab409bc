"""Describe a free-beam node by SIFT features of its views, and match two nodes.

After paper 001 (Shi & Hong), end of sec. 2 "Node localization" and sec. 3
"single-node matching": once at a node, the robot captures an image along
each opening's direction and keeps its scale-invariant features (SIFT, Lowe
2004) as the node's views. Two views match by their descriptors; a view pair
counts as matched when at least C_th descriptor pairs survive (the paper's
step function f against the matching threshold C_th). Two nodes are compared
like two gears in engagement: each view is a tooth, the views are kept in
counter-clockwise order of their openings, and the best cyclic alignment of
the teeth is the match, so the heading the robot arrived with does not matter.

Descriptor pairs are kept by Lowe's ratio test: the nearest descriptor of
the other view must be clearly nearer than the second nearest.

Images are numpy arrays (grey H x W, or colour H x W x 3 in OpenCV's BGR
order; uint8, or floats in [0, 1]). A panoramic camera is not assumed here;
:func:`view_along` cuts the view along a direction out of an unwrapped
360-degree panorama when one is available. Angles are radians. OpenCV's SIFT
and brute-force matcher are deterministic, and so is everything here.
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import cv2
import numpy as np

TWO_PI = 2.0 * math.pi
DESCRIPTOR_SIZE = 128


class SiftConfig(NamedTuple):
    """SIFT extraction and matching.

    max_features: keep at most this many keypoints per view (0: all).
    contrast_threshold: OpenCV's SIFT contrast threshold (lower: more keypoints).
    ratio: Lowe's ratio test: keep a pair when nearest < ratio * second nearest.
    min_matches: C_th: a view pair with at least this many kept pairs is matched.
    """

    max_features: int = 500
    contrast_threshold: float = 0.04
    ratio: float = 0.75
    min_matches: int = 8


class ViewFeatures(NamedTuple):
    """SIFT features of one view.

    direction: the opening the view looks along, radians (robot or world frame,
        as the caller gives it).
    keypoints: (n, 4) float array: x, y (pixels), size (pixels), angle (degrees).
    descriptors: (n, 128) float32 array, one row per keypoint.
    """

    direction: float
    keypoints: np.ndarray
    descriptors: np.ndarray


class NodeDescription(NamedTuple):
    """A node's views, counter-clockwise by direction (the teeth of the gear)."""

    views: tuple[ViewFeatures, ...]


class NodeMatch(NamedTuple):
    """The best alignment of two nodes' views.

    shift: view i of the first node faces view (i + shift) mod n of the second.
    score: mean view similarity over the larger node's views (unaligned teeth
        count 0), in [0, 1].
    view_matches: kept descriptor pairs per view of the first node.
    engaged: views of the first node that are matched (>= C_th pairs).
    same: every view of both nodes is matched (same number of views, all engaged).
    """

    shift: int
    score: float
    view_matches: tuple[int, ...]
    engaged: int
    same: bool


# ------------------------------------------------------------------ images
def to_grey(image: np.ndarray) -> np.ndarray:
    """A uint8 grey image from a grey or BGR image, uint8 or float in [0, 1]."""
    image = np.asarray(image)
    if image.ndim == 3 and image.shape[2] == 3:
        pass
    elif image.ndim != 2:
        raise ValueError(f"an image must be H x W or H x W x 3, got shape {image.shape}")
    if image.shape[0] < 16 or image.shape[1] < 16:
        raise ValueError(f"an image must be at least 16 x 16 pixels, got {image.shape[:2]}")
    if image.dtype != np.uint8:
        if not np.issubdtype(image.dtype, np.floating):
            raise ValueError(f"an image must be uint8 or float in [0, 1], got dtype {image.dtype}")
        image = np.clip(np.round(image * 255.0), 0, 255).astype(np.uint8)
    if image.ndim == 3:
        image = cv2.cvtColor(np.ascontiguousarray(image), cv2.COLOR_BGR2GRAY)
    return np.ascontiguousarray(image)


def view_along(panorama: np.ndarray, direction: float, fov: float = math.radians(60.0), *,
               column0_angle: float = 0.0, clockwise: bool = True) -> np.ndarray:
    """The part of an unwrapped 360-degree panorama centred on ``direction`` (radians).

    Column 0 looks along ``column0_angle``; columns go clockwise (turning
    right, as an unwrapped cylinder seen from inside) unless ``clockwise`` is
    False. ``fov`` is the width of the cut, radians in (0, 2 pi]; it wraps
    around the panorama's seam.
    """
    panorama = np.asarray(panorama)
    if panorama.ndim not in (2, 3):
        raise ValueError(f"a panorama must be H x W or H x W x C, got shape {panorama.shape}")
    if not 0.0 < fov <= TWO_PI:
        raise ValueError(f"fov must be in (0, 2 pi] radians, got {fov}")
    width = panorama.shape[1]
    sign = 1.0 if clockwise else -1.0
    centre = sign * (column0_angle - direction) / TWO_PI * width
    half = max(1, int(round(fov / TWO_PI * width / 2.0)))
    columns = np.arange(int(round(centre)) - half, int(round(centre)) + half) % width
    return np.take(panorama, columns, axis=1)


# ---------------------------------------------------------------- features
def describe_view(image: np.ndarray, direction: float = 0.0,
                  config: SiftConfig = SiftConfig()) -> ViewFeatures:
    """SIFT keypoints and descriptors of one view (``cv2.SIFT_create``)."""
    sift = cv2.SIFT_create(nfeatures=config.max_features, contrastThreshold=config.contrast_threshold)
    keypoints, descriptors = sift.detectAndCompute(to_grey(image), None)
    if descriptors is None or not keypoints:
        return ViewFeatures(float(direction), np.zeros((0, 4)), np.zeros((0, DESCRIPTOR_SIZE), np.float32))
    points = np.array([(k.pt[0], k.pt[1], k.size, k.angle) for k in keypoints], dtype=float)
    return ViewFeatures(float(direction), points, np.asarray(descriptors, dtype=np.float32))


def describe_node(images: Sequence[np.ndarray], directions: Sequence[float],
                  config: SiftConfig = SiftConfig()) -> NodeDescription:
    """A node from one image along each of its openings (paper 001, sec. 2), its views
    ordered counter-clockwise by direction."""
    if len(images) != len(directions):
        raise ValueError(f"need one image per opening direction, got {len(images)} images and "
                         f"{len(directions)} directions")
    if not images:
        raise ValueError("a node needs at least one view")
    views = [describe_view(img, d, config) for img, d in zip(images, directions)]
    views.sort(key=lambda v: math.fmod(math.fmod(v.direction, TWO_PI) + TWO_PI, TWO_PI))
    return NodeDescription(tuple(views))


# ---------------------------------------------------------------- matching
def match_views(a: ViewFeatures, b: ViewFeatures, ratio: float = SiftConfig().ratio) -> int:
    """Descriptor pairs of ``a`` whose nearest neighbour in ``b`` passes the ratio test."""
    if not 0.0 < ratio <= 1.0:
        raise ValueError(f"ratio must be in (0, 1], got {ratio}")
    if len(a.descriptors) == 0 or len(b.descriptors) < 2:
        return 0
    matcher = cv2.BFMatcher(cv2.NORM_L2)
    pairs = matcher.knnMatch(a.descriptors, b.descriptors, k=2)
    return sum(1 for p in pairs if len(p) == 2 and p[0].distance < ratio * p[1].distance)


def view_similarity(a: ViewFeatures, b: ViewFeatures, ratio: float = SiftConfig().ratio) -> float:
    """Kept descriptor pairs over the keypoints of the view with fewer, in [0, 1]."""
    fewer = min(len(a.descriptors), len(b.descriptors))
    return min(1.0, match_views(a, b, ratio) / fewer) if fewer else 0.0


def match_nodes(a: NodeDescription, b: NodeDescription, config: SiftConfig = SiftConfig()) -> NodeMatch:
    """The best cyclic alignment of two nodes' views ("gear engagement", paper 001 sec. 3):
    most engaged teeth first, then the highest score, then the smallest shift."""
    if not a.views or not b.views:
        raise ValueError("both nodes need at least one view")
    n, m = len(a.views), len(b.views)
    counts = [[match_views(va, vb, config.ratio) for vb in b.views] for va in a.views]
    sims = [[view_similarity(va, vb, config.ratio) for vb in b.views] for va in a.views]
    best: NodeMatch | None = None
    for shift in range(m):
        # each view of the smaller node faces one distinct view of the other
        aligned = [(i, (i + shift) % m) for i in range(n)][:min(n, m)]
        per_view = [0] * n
        for i, j in aligned:
            per_view[i] = counts[i][j]
        engaged = sum(1 for i, _ in aligned if per_view[i] >= config.min_matches)
        score = sum(sims[i][j] for i, j in aligned) / max(n, m)
        candidate = NodeMatch(shift, score, tuple(per_view), engaged, n == m and engaged == n)
        if best is None or (candidate.engaged, candidate.score) > (best.engaged, best.score):
            best = candidate
    return best
