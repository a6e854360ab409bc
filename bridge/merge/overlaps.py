"""The overlap test of path merging (paper 003, section 4): the similarity
matrix proposes (4.1), the Viterbi alignment (:mod:`bridge.merge.hmm`) and
Algorithm 4.1 confirm (4.2).
"""
from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

from bridge.merge.bmm import BernoulliMixture
from bridge.merge.hmm import Alignment, HmmParams, viterbi_align


def similarity_matrix(model: BernoulliMixture, first: np.ndarray, second: np.ndarray) -> np.ndarray:
    """(len(first), len(second)) similarities in [0, 1] (section 4.1, Fig. 6).

    The paper's metric counts "features the views have in common after
    reducing the dimensionality with the BMM": each view is reduced to its
    posterior over the mixture's components, and two views' similarity is the
    cosine of their posteriors. Cosine rather than the plain product
    sum_m p(m|a) p(m|b): when EM shares one kind of view between two
    components (posterior 0.5 / 0.5), two such views still score 1.
    """
    a = np.exp(model.log_posterior(first))
    b = np.exp(model.log_posterior(second))
    a /= np.linalg.norm(a, axis=1, keepdims=True)
    b /= np.linalg.norm(b, axis=1, keepdims=True)
    return np.clip(a @ b.T, 0.0, 1.0)


class OverlapParams(NamedTuple):
    """Thresholds of the overlap test.

    ``min_overlap``: the minimum trajectory length for declaring overlap
    (Algorithm 4.1's ``min t_new``), in views. ``similarity``: a view pair
    with at least this similarity is "similar" (section 4.1). ``max_skip``:
    consecutive views of an overlap may skip at most this many reference
    views ("similar nodes relatively close to each other"). ``min_similar``:
    the fraction of a window's views that must be similar to their aligned
    reference view (the rest are taken as sensor noise).
    """

    min_overlap: int = 3
    similarity: float = 0.5
    max_skip: int = 1
    min_similar: float = 0.6

    def check(self) -> None:
        """ValueError naming the first threshold outside its range."""
        if self.min_overlap < 1:
            raise ValueError(f"OverlapParams.min_overlap must be >= 1, got {self.min_overlap}")
        if not 0.0 <= self.similarity <= 1.0 or not 0.0 < self.min_similar <= 1.0:
            raise ValueError("OverlapParams.similarity must be in [0, 1] and min_similar in (0, 1]")
        if self.max_skip < 0:
            raise ValueError(f"OverlapParams.max_skip must be >= 0, got {self.max_skip}")


class Overlap(NamedTuple):
    """One overlapping segment: query views ``query_start .. query_stop - 1``
    align to reference views ``reference_start .. reference_stop - 1``.
    ``pairs`` are the (query view, reference view) correspondences. When
    ``reversed``, the query runs along the reference backwards and the
    reference range is still given in the reference's own order."""

    query_start: int
    query_stop: int
    reference_start: int
    reference_stop: int
    pairs: tuple[tuple[int, int], ...]
    reversed: bool = False


def _window_overlaps(place_of: Sequence[int], similar: Sequence[bool], start: int,
                     params: OverlapParams) -> bool:
    """TEST of Algorithm 4.1 on the window of ``min_overlap`` query views from
    ``start``: every view aligned to a place (none lost), aligned places
    strictly increasing with at most ``max_skip`` skipped between neighbours,
    the first and last views similar and enough of the rest similar."""
    stop = start + params.min_overlap
    places = place_of[start:stop]
    if min(places) < 0:
        return False
    if any(not 1 <= b - a <= params.max_skip + 1 for a, b in zip(places, places[1:])):
        return False
    hits = similar[start:stop]
    return bool(hits[0] and hits[-1] and sum(hits) >= params.min_similar * len(hits))


def true_runs(flags: Sequence[bool]) -> list[tuple[int, int]]:
    """Maximal runs of True as half-open (start, stop) ranges."""
    runs, start = [], None
    for i, flag in enumerate([*flags, False]):
        if flag and start is None:
            start = i
        elif not flag and start is not None:
            runs.append((start, i))
            start = None
    return runs


def overlaps_from_alignment(alignment: Alignment, similarity: np.ndarray,
                            params: OverlapParams = OverlapParams()) -> list[Overlap]:
    """Algorithm 4.1 on one alignment: the overlapping segments of the query.

    As printed, the algorithm steps through the new sequence in windows of
    ``min t_new`` views, adds a window to the non-overlapped hypothesis H when
    TEST finds no overlap, and drops it otherwise. We slide the window one
    view at a time, so an overlap need not start on a window boundary: a view
    overlaps when some passing window holds it, and overlapping views form
    maximal runs. A run is cut where its aligned places stop increasing.
    """
    params.check()
    place_of = alignment.place_of
    similar = [p >= 0 and bool(similarity[t, p] >= params.similarity) for t, p in enumerate(place_of)]
    covered = [False] * len(place_of)
    for start in range(len(place_of) - params.min_overlap + 1):
        if _window_overlaps(place_of, similar, start, params):
            covered[start:start + params.min_overlap] = [True] * params.min_overlap
    out = []
    for start, stop in true_runs(covered):
        pairs = tuple((t, place_of[t]) for t in range(start, stop))
        out.append(Overlap(start, stop, pairs[0][1], pairs[-1][1] + 1, pairs))
    return out


def _reverse_overlap(overlap: Overlap, n_reference: int) -> Overlap:
    """An overlap found against the reversed reference, in the reference's order."""
    pairs = tuple((q, n_reference - 1 - r) for q, r in overlap.pairs)
    first = min(r for _, r in pairs)
    last = max(r for _, r in pairs)
    return Overlap(overlap.query_start, overlap.query_stop, first, last + 1, pairs, True)


def find_overlaps(model: BernoulliMixture, reference: np.ndarray, query: np.ndarray, *,
                  hmm: HmmParams = HmmParams(), params: OverlapParams = OverlapParams(),
                  both_directions: bool = False) -> list[Overlap]:
    """The two-step procedure of section 4: the similarity matrix proposes
    (4.1), the Viterbi alignment and Algorithm 4.1 confirm (4.2).

    With ``both_directions`` (our extension) the query is also aligned
    against the reversed reference; overlaps of the two passes that share
    query views are resolved in favour of the longer one.
    """
    found = overlaps_from_alignment(viterbi_align(model, reference, query, hmm),
                                    similarity_matrix(model, query, reference), params)
    if both_directions:
        flipped = reference[::-1]
        backwards = overlaps_from_alignment(viterbi_align(model, flipped, query, hmm),
                                            similarity_matrix(model, query, flipped), params)
        found += [_reverse_overlap(o, len(reference)) for o in backwards]
    return _disjoint(found)


def _disjoint(overlaps: list[Overlap]) -> list[Overlap]:
    """Keep the longest overlaps first, dropping any that shares a query view
    or a reference view with one kept; in query order."""
    kept: list[Overlap] = []
    used_q: set[int] = set()
    used_r: set[int] = set()
    for o in sorted(overlaps, key=lambda o: (-(o.query_stop - o.query_start), o.query_start, o.reversed)):
        qs = set(range(o.query_start, o.query_stop))
        rs = set(range(o.reference_start, o.reference_stop))
        if qs & used_q or rs & used_r:
            continue
        kept.append(o)
        used_q |= qs
        used_r |= rs
    return sorted(kept, key=lambda o: o.query_start)
