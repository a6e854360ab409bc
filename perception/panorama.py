"""Radial edges of unwrapped 360-degree panoramas (paper 002, section 4.2).

After paper 002 (the Spatial Semantic Hierarchy on a robot with an
omnidirectional camera). Its camera sees the scene in a convex mirror with a
vertical axis, so vertical edges of the building ("door-posts, corners between
two walls, the lateral edges of furniture", section 3) become radial lines of
the image, the azimuth of a radial line is the azimuth of the edge, and a
rotation of the robot only shifts every azimuth by the same angle. Here the
image is already unwrapped (a cylinder: column = azimuth, row = elevation), so
a radial line is a column of edge pixels.

* :func:`edge_image` (section 4.2, "The implemented Sensory Level"): the image
  is smoothed with the 5x5 kernel of the paper's Table 1 (normalised to sum
  1; the paper uses it as the weight matrix of its colour gradient) and edges
  are found with OpenCV's Canny on all three colour channels (OpenCV takes
  the strongest channel's gradient: our stand-in for the paper's scalar colour
  gradient). The paper's radial bias of non-maxima suppression becomes a
  verticality test: an edge pixel is kept when its horizontal gradient
  dominates the vertical one. Before that, the image is scaled so that its
  99th intensity percentile is 255: a global brightness change then leaves
  the edges alone.
* :func:`radial_edges` (section 4.2, the simplified Hough transform): the
  histogram of edge pixels over columns (the paper's angular histogram),
  pooled over a column and its two neighbours, and a radial line wherever
  the count reaches the minimal length. The paper sets 60 pixels
  empirically; its lines run across the mirror annulus of a 480-line camera
  image, about 240 pixels of radius, so 60 pixels is a quarter of the radial
  extent, and our default is a quarter of the image height (30 of 120 rows).

Frames and units: images are ``(H, W)`` or ``(H, W, 3)`` uint8 numpy arrays of
an unwrapped 360-degree cylinder. Column ``c`` looks at bearing
``(W/2 - c) * 2 pi / W`` radians counter-clockwise from the robot's heading
(:func:`column_to_bearing`): the centre column is straight ahead, column 0
straight back. Bearings are radians in [-pi, pi). This module never sees
the simulator; it takes arrays (or reads an image file, :func:`read_panorama`).
Place signatures built on these edges are in :mod:`perception.radial`, the
events of a travel in :mod:`perception.travel_events`.
"""
from __future__ import annotations

from typing import NamedTuple

import cv2
import numpy as np

from perception.angles import TAU, wrap_angle

#: Paper 002, Table 1: the 5x5 kernel of its edge-detector filter.
TABLE1_KERNEL = np.array([[1, 1, 2, 1, 1],
                          [1, 2, 3, 2, 1],
                          [2, 3, 0, 3, 2],
                          [1, 2, 3, 2, 1],
                          [1, 1, 2, 1, 1]], dtype=float)


class RadialConfig(NamedTuple):
    """Edge and radial-line detection parameters (pixels, grey levels, radians)."""

    canny_low: float = 20.0          # hysteresis thresholds on the normalised, smoothed image
    canny_high: float = 50.0
    verticality: float = 1.5         # keep an edge pixel when |d/dx| >= verticality * |d/dy|
    min_length: float = 0.25         # minimal radial-line length as a fraction of the image height
    pool: int = 1                    # columns pooled each side of a column in the histogram
    min_separation: int = 3          # columns between two radial lines
    pad: int = 8                     # columns wrapped round each side (the image is a cylinder)

    def min_pixels(self, height: int) -> float:
        """The minimal length in pixels for an image ``height`` rows tall."""
        return self.min_length * height


class RadialEdge(NamedTuple):
    """One radial line (a vertical edge of the scene).

    ``bearing`` radians (robot frame, CCW, [-pi, pi)); ``column`` its
    fractional column; ``length`` edge pixels counted over the pooled
    columns, as a fraction of the image height (near edges are long, far
    ones short); ``top`` and ``bottom`` the first and last row holding its
    edge pixels.
    """

    bearing: float
    column: float
    length: float
    top: int
    bottom: int


# ---- frames ---------------------------------------------------------------------------

def column_to_bearing(column, width: int):
    """Bearing (radians CCW from straight ahead, wrapped to [-pi, pi)) of a (fractional)
    column of a ``width``-column panorama: ``(W/2 - c) * 2 pi / W``."""
    if width <= 0:
        raise ValueError(f"image width must be positive, got {width}")
    return wrap_angle((width / 2.0 - np.asarray(column, dtype=float)) * (TAU / width))



# ---- edges ----------------------------------------------------------------------------

def check_image(image: np.ndarray) -> np.ndarray:
    """The image as a uint8 (H, W) or (H, W, 3) array, or a ValueError naming the problem."""
    arr = np.asarray(image)
    if arr.ndim not in (2, 3) or (arr.ndim == 3 and arr.shape[2] not in (1, 3)):
        raise ValueError(f"expected an (H, W) or (H, W, 3) image, got shape {arr.shape}")
    if arr.shape[0] < 5 or arr.shape[1] < 8:
        raise ValueError(f"image too small for 5x5 smoothing: {arr.shape[:2]}")
    if arr.dtype != np.uint8:
        if np.issubdtype(arr.dtype, np.floating) and arr.size and np.nanmax(arr) <= 1.0:
            arr = arr * 255.0
        arr = np.clip(np.nan_to_num(arr), 0, 255).astype(np.uint8)
    if arr.ndim == 3 and arr.shape[2] == 1:
        arr = arr[:, :, 0]
    return arr


def normalise_brightness(image: np.ndarray, percentile: float = 99.0) -> np.ndarray:
    """Scale intensities so their ``percentile`` maps to 255 (uint8 out): a global
    gain in the illumination is undone, so edges do not depend on it."""
    arr = image.astype(np.float32)
    top = float(np.percentile(arr, percentile))
    if top <= 0:
        return image.copy()
    return np.clip(arr * (255.0 / top), 0, 255).astype(np.uint8)


def smooth(image: np.ndarray) -> np.ndarray:
    """The image smoothed with paper 002's Table 1 kernel, normalised to sum 1."""
    return cv2.filter2D(image, -1, (TABLE1_KERNEL / TABLE1_KERNEL.sum()).astype(np.float32),
                        borderType=cv2.BORDER_REPLICATE)


def edge_image(image: np.ndarray, config: RadialConfig = RadialConfig()) -> np.ndarray:
    """Boolean (H, W) image of *vertical* edge pixels (section 4.2).

    Brightness normalisation, Table 1 smoothing, Canny (all channels), then
    only pixels whose horizontal gradient is at least ``verticality`` times
    the vertical one. The image is padded by wrapping columns round, so an
    edge on the seam (straight behind) is found like any other.
    """
    img = check_image(image)
    pad = min(config.pad, img.shape[1] // 2)
    wrapped = np.concatenate([img[:, -pad:], img, img[:, :pad]], axis=1) if pad else img
    smoothed = smooth(normalise_brightness(wrapped))
    edges = cv2.Canny(smoothed, config.canny_low, config.canny_high, L2gradient=True) > 0
    grey = smoothed if smoothed.ndim == 2 else smoothed.astype(np.float32).max(axis=2)
    grey = grey.astype(np.float32)
    gx = np.abs(cv2.Sobel(grey, cv2.CV_32F, 1, 0, ksize=3))
    gy = np.abs(cv2.Sobel(grey, cv2.CV_32F, 0, 1, ksize=3))
    if smoothed.ndim == 3:   # the strongest channel's gradients
        chans = smoothed.astype(np.float32)
        gx = np.max([np.abs(cv2.Sobel(chans[:, :, i], cv2.CV_32F, 1, 0, ksize=3)) for i in range(3)], axis=0)
        gy = np.max([np.abs(cv2.Sobel(chans[:, :, i], cv2.CV_32F, 0, 1, ksize=3)) for i in range(3)], axis=0)
    vertical = edges & (gx >= config.verticality * gy)
    return vertical[:, pad:pad + img.shape[1]] if pad else vertical


def column_histogram(edges: np.ndarray) -> np.ndarray:
    """Edge pixels per column: the unwrapped image's angular histogram."""
    return np.asarray(edges, dtype=bool).sum(axis=0).astype(float)


def radial_edges(image: np.ndarray, config: RadialConfig = RadialConfig()) -> tuple[RadialEdge, ...]:
    """The radial lines of a panorama (section 4.2), by bearing, counter-clockwise from -pi.

    A column is a radial line when its pooled histogram count (itself and
    ``pool`` neighbours each side, wrapping round) reaches the minimal length
    and is the largest within ``min_separation`` columns; its bearing is the
    count-weighted mean column of the pool.
    """
    edges = edge_image(image, config)
    return radial_edges_from_edges(edges, config)


def radial_edges_from_edges(edges: np.ndarray, config: RadialConfig = RadialConfig()) -> tuple[RadialEdge, ...]:
    """:func:`radial_edges` on an already computed boolean edge image."""
    height, width = edges.shape
    hist = column_histogram(edges)
    offsets = np.arange(-config.pool, config.pool + 1)
    pooled = sum(np.roll(hist, -o) for o in offsets)
    threshold = config.min_pixels(height)
    sep = max(1, int(config.min_separation))
    neighbourhood = np.max([np.roll(pooled, -o) for o in range(-sep, sep + 1) if o != 0], axis=0)
    # a strict maximum against the left side, >= against the right: one line per plateau
    left = np.max([np.roll(pooled, o) for o in range(1, sep + 1)], axis=0)
    peaks = np.flatnonzero((pooled >= threshold) & (pooled >= neighbourhood) & (pooled > left))
    out = []
    for c in peaks:
        cols = (c + offsets) % width
        weights = hist[cols]
        centre = c + float(np.dot(offsets, weights) / max(weights.sum(), 1e-9))
        rows = np.flatnonzero(edges[:, cols].any(axis=1))
        out.append(RadialEdge(float(column_to_bearing(centre % width, width)), float(centre % width),
                              float(pooled[c] / height), int(rows.min()), int(rows.max())))
    return tuple(sorted(out, key=lambda e: e.bearing))


def radial_bearings(image: np.ndarray, config: RadialConfig = RadialConfig()) -> np.ndarray:
    """Bearings (radians, [-pi, pi), ascending) of the radial lines of a panorama."""
    return np.array([e.bearing for e in radial_edges(image, config)])


# ---- image files ----------------------------------------------------------------------

def read_panorama(path: str) -> np.ndarray:
    """An image file as the RGB uint8 (H, W, 3) array this module expects (the simulator's
    layout; OpenCV reads BGR), or a ValueError naming the file and what is wrong."""
    try:
        with open(path, "rb"):
            pass
    except OSError as exc:
        raise ValueError(f"{path}: cannot open ({exc.strerror or exc})") from None
    bgr = cv2.imread(path, cv2.IMREAD_COLOR)
    if bgr is None:
        raise ValueError(f"{path}: not a readable image (OpenCV cannot decode it)")
    try:
        return check_image(cv2.cvtColor(bgr, cv2.COLOR_BGR2RGB))
    except ValueError as exc:
        raise ValueError(f"{path}: {exc}") from None
