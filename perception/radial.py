"""Radial edges in panoramic images and rotation-invariant place signatures (paper 002).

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
* :func:`signature` and :func:`similarity` (section 3, rotational
  invariance, the "exploring around the block" problem): a place's
  signature is the circular sequence of angular gaps between its radial
  edges (with each edge's apparent length), which does not depend on the
  heading the robot arrives with; two signatures are compared over every
  rotation that brings an edge of one onto an edge of the other, scoring the
  share of edges matched within a tolerance (Dice). A magnitude spectrum of
  the edges' bearings (also rotation invariant) feeds :func:`view_code`.
* :func:`edge_events` (section 4.3, the events of a translation): edges are
  tracked from image to image; an edge that starts a track "exits from
  occlusion" (a disocclusion), one whose track ends "disappears, because
  occluded"; two tracked edges passing through 180 degrees apart (a door's
  posts when the robot passes through it, the corners of a corridor's mouth)
  are a place cue, two such pairs at once a stronger one.
* :func:`view_code` (for the classic view mode's ``view(T, W)``, SPEC
  section 3): a short string from the signature, quantised.

Frames and units: images are ``(H, W)`` or ``(H, W, 3)`` uint8 numpy arrays of
an unwrapped 360-degree cylinder. Column ``c`` looks at bearing
``(W/2 - c) * 2 pi / W`` radians counter-clockwise from the robot's heading
(:func:`column_to_bearing`): the centre column is straight ahead, column 0
straight back. Bearings are radians in [-pi, pi). This module never sees
the simulator; it takes arrays.
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import cv2
import numpy as np

TAU = 2.0 * math.pi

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


class Signature(NamedTuple):
    """The rotation-invariant description of a place from its radial edges.

    ``gaps`` (n,): angular gaps (radians, summing to 2 pi for n >= 1) from
    each edge to the next counter-clockwise, starting at an arbitrary edge;
    ``lengths`` (n,): each edge's length (fraction of the image height), in
    the same order; ``spectrum`` (k,): magnitudes of the first k circular
    harmonics of the edges' bearings, length-weighted, divided by the total
    weight (0..1; rotation changes only their phases). ``anchor`` is the
    bearing of the first edge in the image it came from (not part of the
    invariant signature; it turns a rotation found by :func:`match` into a
    heading difference).
    """

    gaps: np.ndarray
    lengths: np.ndarray
    spectrum: np.ndarray
    anchor: float

    @property
    def count(self) -> int:
        return len(self.gaps)

    def bearings(self) -> np.ndarray:
        """Bearings of the edges relative to the first edge (radians, [0, 2 pi))."""
        if self.count == 0:
            return np.zeros(0)
        return np.concatenate([[0.0], np.cumsum(self.gaps[:-1])])


class Match(NamedTuple):
    """Result of comparing two signatures: ``score`` (Dice share of matched edges,
    0..1), ``matched`` edge pairs, and ``rotation`` (radians): the second
    image's edges turned by it lie on the first's (bearing_a = bearing_b +
    rotation, in the images' own frames)."""

    score: float
    matched: int
    rotation: float


class EdgeEvent(NamedTuple):
    """An event along a travel (paper 002, section 4.3).

    ``frame``: index of the image where it is seen; ``kind``: ``"appear"``
    (an edge exits from occlusion), ``"vanish"`` (an edge becomes occluded),
    ``"opposite"`` (two edges pass through 180 degrees apart) or
    ``"double-opposite"`` (two such pairs in the same frame); ``bearings``: the
    edges' bearings in that frame (radians); ``tracks``: their track ids.
    """

    frame: int
    kind: str
    bearings: tuple[float, ...]
    tracks: tuple[int, ...]


# ---- frames ---------------------------------------------------------------------------

def column_to_bearing(column, width: int):
    """Bearing (radians CCW from straight ahead, wrapped to [-pi, pi)) of a (fractional)
    column of a ``width``-column panorama: ``(W/2 - c) * 2 pi / W``."""
    if width <= 0:
        raise ValueError(f"image width must be positive, got {width}")
    return wrap((width / 2.0 - np.asarray(column, dtype=float)) * (TAU / width))


def bearing_to_column(bearing, width: int):
    """The fractional column (0..W) looking at ``bearing`` radians."""
    if width <= 0:
        raise ValueError(f"image width must be positive, got {width}")
    return (width / 2.0 - np.asarray(bearing, dtype=float) * (width / TAU)) % width


def wrap(angle):
    """Angle(s) wrapped into [-pi, pi)."""
    return (np.asarray(angle, dtype=float) + math.pi) % TAU - math.pi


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


# ---- signatures -----------------------------------------------------------------------

def signature(edges: Sequence[RadialEdge] | np.ndarray, harmonics: int = 8,
              lengths: Sequence[float] | None = None) -> Signature:
    """The rotation-invariant signature of a place from its radial edges.

    ``edges``: :class:`RadialEdge` values, or an array of bearings (radians)
    with optional ``lengths`` (default 1 each).
    """
    if harmonics < 1:
        raise ValueError(f"harmonics must be >= 1, got {harmonics}")
    if len(edges) and isinstance(edges[0], RadialEdge):
        bearings = np.array([e.bearing for e in edges], dtype=float)
        weight = np.array([e.length for e in edges], dtype=float)
    else:
        bearings = np.asarray(edges, dtype=float).ravel()
        weight = np.ones(len(bearings)) if lengths is None else np.asarray(lengths, dtype=float).ravel()
        if len(weight) != len(bearings):
            raise ValueError(f"{len(bearings)} bearings but {len(weight)} lengths")
    if not np.all(np.isfinite(bearings)):
        raise ValueError("bearings must be finite")
    order = np.argsort(bearings % TAU)
    b = bearings[order] % TAU
    weight = weight[order]
    gaps = (np.roll(b, -1) - b) % TAU
    if len(b) == 1:
        gaps = np.array([TAU])
    k = np.arange(1, harmonics + 1)
    total = weight.sum()
    if total > 0:
        spectrum = np.abs(np.exp(1j * np.outer(k, b)) @ weight) / total
    else:
        spectrum = np.zeros(harmonics)
    anchor = float(wrap(b[0])) if len(b) else 0.0
    return Signature(gaps, weight, spectrum, anchor)


def image_signature(image: np.ndarray, config: RadialConfig = RadialConfig(), harmonics: int = 8) -> Signature:
    """:func:`signature` of :func:`radial_edges` of an image."""
    return signature(radial_edges(image, config), harmonics)


def match(a: Signature, b: Signature, tolerance: float = math.radians(3.0),
          near_tolerance: float = math.radians(4.0), length_ratio: float = 0.5,
          weighted: bool = True) -> Match:
    """The best rotation between two signatures and how well they agree under it.

    Every rotation that puts an edge of ``b`` exactly on an edge of ``a`` is
    tried (so the result does not depend on either heading). Under each, two
    edges may pair when their bearings differ by at most ``tolerance +
    near_tolerance * L`` radians, L the longer edge's length (fraction of the
    image height, at most 1): near edges are long and move most when the robot
    stops a little off the place; and when the shorter edge is at least
    ``length_ratio`` of the longer (0: any lengths). Edges pair off one to one,
    nearest first. The score is the Dice share of matched edges, each edge
    weighted by its length when ``weighted`` (``2 sum min(l_a, l_b) / (sum
    l_a + sum l_b)``), by 1 otherwise. Two empty signatures score 1.
    """
    na, nb = a.count, b.count
    if na == 0 and nb == 0:
        return Match(1.0, 0, 0.0)
    if na == 0 or nb == 0:
        return Match(0.0, 0, 0.0)
    ba, bb = a.bearings(), b.bearings()
    la, lb = a.lengths[:, None], b.lengths[None, :]
    compatible = np.minimum(la, lb) >= length_ratio * np.maximum(la, lb)
    reach = tolerance + near_tolerance * np.minimum(np.maximum(la, lb), 1.0)
    pair_weight = np.minimum(la, lb) if weighted else np.ones((na, nb))
    total = float(a.lengths.sum() + b.lengths.sum()) if weighted else float(na + nb)
    rotations = (ba[:, None] - bb[None, :])[compatible]
    if len(rotations) == 0 or total <= 0:
        return Match(0.0, 0, 0.0)
    # circular distance of every edge pair under every candidate rotation: (R, na, nb)
    diff = np.abs(wrap(ba[None, :, None] - bb[None, None, :] - rotations[:, None, None]))
    close = (diff <= reach[None]) & compatible[None]
    # an upper bound first (each edge's best partner), exact greedy pairing on the best few
    w = np.where(close, pair_weight[None], 0.0)
    bound = np.minimum(w.max(axis=2).sum(axis=1), w.max(axis=1).sum(axis=1))
    best, best_weight = Match(0.0, 0, 0.0), 0.0
    for r in np.argsort(-bound, kind="stable")[:8]:
        if bound[r] <= best_weight:
            break
        rows, cols = greedy_pairs(diff[r], close[r])
        got = float(pair_weight[rows, cols].sum())
        if got > best_weight:
            offset = float(np.mean(wrap(ba[rows] - bb[cols] - rotations[r])))
            best_weight = got
            best = Match(2.0 * got / total, len(rows), float(wrap(rotations[r] + offset + a.anchor - b.anchor)))
    return best


def greedy_pairs(distance: np.ndarray, allowed: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One-to-one pairs (row and column indices) taken nearest first among the ``allowed`` ones."""
    rows, cols = np.nonzero(allowed)
    used_r, used_c = set(), set()
    out_r, out_c = [], []
    for i in np.argsort(distance[rows, cols], kind="stable"):
        r, c = int(rows[i]), int(cols[i])
        if r not in used_r and c not in used_c:
            used_r.add(r)
            used_c.add(c)
            out_r.append(r)
            out_c.append(c)
    return np.array(out_r, dtype=np.int64), np.array(out_c, dtype=np.int64)


def similarity(a: Signature, b: Signature, **options) -> float:
    """Similarity of two place signatures, 0..1: the score of :func:`match` (same options)."""
    return match(a, b, **options).score


def spectrum_distance(a: Signature, b: Signature) -> float:
    """Euclidean distance between the magnitude spectra (rotation invariant, 0..~2)."""
    return float(np.linalg.norm(a.spectrum - b.spectrum))


# ---- events along a travel ------------------------------------------------------------

def opposite_pairs(bearings: Sequence[float], tolerance: float = math.radians(3.0)) -> list[tuple[int, int]]:
    """Pairs (i < j) of edges whose bearings are 180 degrees apart within ``tolerance``."""
    b = np.asarray(bearings, dtype=float)
    if len(b) < 2:
        return []
    off = np.abs(wrap(b[:, None] - b[None, :] - math.pi))
    i, j = np.nonzero(np.triu(off <= tolerance, k=1))
    return list(zip(i.tolist(), j.tolist()))


def frame_bearings(frame) -> tuple[np.ndarray, np.ndarray]:
    """Bearings and lengths of one frame: a sequence of :class:`RadialEdge` or of
    bearings (lengths then 1)."""
    items = list(frame)
    if items and isinstance(items[0], RadialEdge):
        return (np.array([e.bearing for e in items], dtype=float),
                np.array([e.length for e in items], dtype=float))
    b = np.asarray(items, dtype=float).ravel()
    return b, np.ones(len(b))


def track_edges(frames: Sequence, tolerance: float = math.radians(4.0)) -> list[np.ndarray]:
    """Track radial edges through a sequence of images.

    ``frames``: per image, its :class:`RadialEdge` values or bearings (radians).
    Edges of consecutive frames pair off one to one, nearest first, within
    ``tolerance`` radians. Returns per frame an int array: the track id of
    each of its edges (ids count up from 0 in order of appearance).
    """
    ids: list[np.ndarray] = []
    next_id = 0
    prev = np.zeros(0)
    for k, frame in enumerate(frames):
        cur, _ = frame_bearings(frame)
        labels = -np.ones(len(cur), dtype=np.int64)
        if k > 0 and len(cur) and len(prev):
            dist = np.abs(wrap(cur[:, None] - prev[None, :]))
            rows, cols = np.nonzero(dist <= tolerance)
            taken_prev = set()
            for i in np.argsort(dist[rows, cols], kind="stable"):
                r, c = int(rows[i]), int(cols[i])
                if labels[r] < 0 and c not in taken_prev:
                    labels[r] = ids[-1][c]
                    taken_prev.add(c)
        for r in np.flatnonzero(labels < 0):
            labels[r] = next_id
            next_id += 1
        ids.append(labels)
        prev = cur
    return ids


def edge_events(frames: Sequence, tolerance: float = math.radians(4.0), min_frames: int = 3,
                opposite_tolerance: float = math.radians(15.0), abeam: float = math.radians(25.0),
                opposite_length: float = 0.5) -> list[EdgeEvent]:
    """Events of a translation (paper 002, section 4.3).

    ``frames``: per image along a straight travel, its :class:`RadialEdge`
    values (or bearings), in the robot frame with the direction of travel at
    bearing 0. Edges are tracked (:func:`track_edges`). Events:

    * ``appear`` at the first frame of a track (an edge exits from
      occlusion), ``vanish`` at the frame after its last (it became
      occluded); tracks shorter than ``min_frames`` are detection flicker and
      give neither; nothing appears in frame 0 or vanishes after the last.
    * ``opposite``: two tracks whose bearing difference passes through 180
      degrees between one frame and the next (changes sign about it, within
      ``opposite_tolerance`` on both frames), both edges within ``abeam`` of
      the robot's side (90 degrees) and at least ``opposite_length`` long:
      the posts of a door or the corners of a corridor's mouth as the robot
      passes between them. Edges far ahead and far behind along a corridor
      are always nearly opposite and carry no event; the side condition
      leaves them out.
    * ``double-opposite``: two such pairs in the same frame.
    """
    if min_frames < 1:
        raise ValueError(f"min_frames must be >= 1, got {min_frames}")
    frames = list(frames)
    ids = track_edges(frames, tolerance)
    first: dict[int, int] = {}
    last: dict[int, int] = {}
    where: list[dict[int, float]] = []
    strong: list[set[int]] = []
    for k, (labels, frame) in enumerate(zip(ids, frames)):
        b, lengths = frame_bearings(frame)
        where.append({int(t): float(x) for t, x in zip(labels, b)})
        side = np.abs(np.abs(wrap(b)) - math.pi / 2) <= abeam
        strong.append({int(t) for t, ok in zip(labels, side & (lengths >= opposite_length)) if ok})
        for t in labels:
            first.setdefault(int(t), k)
            last[int(t)] = k
    events: list[EdgeEvent] = []
    n = len(frames)
    for t in first:
        if last[t] - first[t] + 1 < min_frames:
            continue
        if first[t] > 0:
            events.append(EdgeEvent(first[t], "appear", (where[first[t]][t],), (t,)))
        if last[t] < n - 1:
            events.append(EdgeEvent(last[t] + 1, "vanish", (where[last[t]][t],), (t,)))
    for k in range(1, n):
        crossing = []
        common = sorted(strong[k - 1] & strong[k])
        for i, ti in enumerate(common):
            for tj in common[i + 1:]:
                d0 = float(wrap(where[k - 1][tj] - where[k - 1][ti] - math.pi))
                d1 = float(wrap(where[k][tj] - where[k][ti] - math.pi))
                if abs(d0) <= opposite_tolerance and abs(d1) <= opposite_tolerance and \
                        (d0 < 0.0 <= d1 or d0 > 0.0 >= d1):
                    crossing.append((ti, tj))
        for ti, tj in crossing:
            events.append(EdgeEvent(k, "opposite", (where[k][ti], where[k][tj]), (ti, tj)))
        if len(crossing) >= 2:
            tracks = tuple(t for pair in crossing for t in pair)
            events.append(EdgeEvent(k, "double-opposite", tuple(where[k][t] for t in tracks), tracks))
    return sorted(events, key=lambda e: (e.frame, e.kind, e.tracks))


# ---- classic-mode views -----------------------------------------------------------------

def view_code(sig: Signature, long_edge: float = 0.9) -> str:
    """A short view constant for the classic mode's ``view(T, W)`` (SPEC section 3).

    ``"r<N>"`` where N is the number of *long* radial edges (length at least
    ``long_edge`` of the image height: vertical structure within about 2 m,
    the place's own corners, door posts and posters). It is rotation
    invariant, so every dstate of a place gets the same view, and coarse on
    purpose: V1 demands that two visits of one place give the *same* view,
    so stability beats distinctiveness (the abducer sorts out aliasing).
    """
    return f"r{int(np.sum(sig.lengths >= long_edge))}"


# ---- command line -------------------------------------------------------------------------

#: Match score at or above which the command line calls two panoramas the same place.
SAME_PLACE_SCORE = 0.60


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


def main(argv: list[str] | None = None) -> int:
    """``python -m perception.radial IMAGE [OTHER]``: radial edges and view code of an unwrapped
    360-degree panorama (PNG etc.), and with a second image their signature match and verdict.

    It shows what perception sees in a recorded or rendered image without the simulator:
    each edge's bearing (degrees CCW from straight ahead, the centre column) and length
    (fraction of the image height). Returns 0, or 2 on bad input (``input error:`` on stderr).
    """
    import argparse
    import sys

    ap = argparse.ArgumentParser(prog="python -m perception.radial",
                                 description="Radial edges, view code and place match of unwrapped "
                                             "360-degree panoramas (paper 002).")
    ap.add_argument("image", help="panorama image file (columns = azimuth, centre column straight ahead)")
    ap.add_argument("other", nargs="?", help="a second panorama: compare the two places")
    args = ap.parse_args(argv)
    try:
        images = [(p, read_panorama(p)) for p in [args.image] + ([args.other] if args.other else [])]
    except ValueError as exc:
        print(f"input error: {exc}", file=sys.stderr)
        return 2
    sigs = []
    for path, image in images:
        edges = radial_edges(image)
        sig = signature(edges)
        sigs.append(sig)
        print(f"{path}: {image.shape[1]} x {image.shape[0]} pixels, {len(edges)} radial edges")
        for e in edges:
            print(f"  bearing {math.degrees(e.bearing):+7.1f} deg  length {e.length:.2f}")
        print(f"  view code: {view_code(sig)}")
    if len(sigs) == 2:
        score = match(*sigs).score
        verdict = "same place" if score >= SAME_PLACE_SCORE else "different places"
        print(f"match score {score:.3f} (threshold {SAME_PLACE_SCORE:.2f}): {verdict}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
