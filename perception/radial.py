"""Rotation-invariant place signatures from the radial edges of panoramas (paper 002).

After paper 002 (the Spatial Semantic Hierarchy on a robot with an
omnidirectional camera): vertical edges of the building become radial lines
of its mirror image, and a rotation of the robot only shifts their azimuths.
The edges themselves are found in :mod:`perception.panorama` (sections 4.2:
Table 1 smoothing, Canny, the angular histogram), the events of a travel in
:mod:`perception.travel_events` (section 4.3). Here:

* :func:`signature` and :func:`similarity` (section 3, rotational
  invariance, the "exploring around the block" problem): a place's
  signature is the circular sequence of angular gaps between its radial
  edges (with each edge's apparent length), which does not depend on the
  heading the robot arrives with; two signatures are compared over every
  rotation that brings an edge of one onto an edge of the other, scoring the
  share of edges matched within a tolerance (Dice). A magnitude spectrum of
  the edges' bearings (also rotation invariant) is kept with it.
* :func:`view_code` (for the classic view mode's ``view(T, W)``, SPEC
  section 3): a short string from the signature, quantised.
* :data:`SAME_PLACE_SCORE`: the match score at or above which two panoramas
  show the same place.

``python -m perception.radial IMAGE [OTHER]`` prints an image's radial edges
and view code, and with a second image the match score and verdict.
Bearings are radians in [-pi, pi), robot frame, counter-clockwise. This
module never sees the simulator; it takes arrays.
"""
from __future__ import annotations

import argparse
import math
import sys
from typing import NamedTuple, Sequence

import numpy as np

from perception.angles import TAU, wrap_angle
from perception.panorama import RadialConfig, RadialEdge, radial_edges, read_panorama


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


#: Match score at or above which two panoramas show the same place: the one definition, for the
#: command line's verdict here and for the appearance facts of the bridge.
SAME_PLACE_SCORE = 0.60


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
    anchor = float(wrap_angle(b[0])) if len(b) else 0.0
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
    diff = np.abs(wrap_angle(ba[None, :, None] - bb[None, None, :] - rotations[:, None, None]))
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
            offset = float(np.mean(wrap_angle(ba[rows] - bb[cols] - rotations[r])))
            best_weight = got
            best = Match(2.0 * got / total, len(rows), float(wrap_angle(rotations[r] + offset + a.anchor - b.anchor)))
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

def main(argv: list[str] | None = None) -> int:
    """``python -m perception.radial IMAGE [OTHER]``: radial edges and view code of an unwrapped
    360-degree panorama (PNG etc.), and with a second image their signature match and verdict.

    It shows what perception sees in a recorded or rendered image without the simulator:
    each edge's bearing (degrees CCW from straight ahead, the centre column) and length
    (fraction of the image height). Returns 0, or 2 on bad input (``input error:`` on stderr).
    """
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
