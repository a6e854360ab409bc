"""Merging paths from view sequences (paper 003: Ferreira, Dias and Santos,
"Merging topological maps for localisation in large environments").

A robot's path is its sequence of views, each a fixed-length binary vector
(a numpy bool array, one row per view; :mod:`bridge.merge.features` turns
LPM-mode visits into such rows). Two paths are merged by finding the parts
where they overlap and removing the overlap from the longer one. The steps,
in the order they run:

1. :func:`bridge.merge.bmm.fit_bernoulli_mixture` - the Bernoulli mixture
   model (BMM) of the Feature Incidence Matrix, fitted by EM (section 2).
2. :func:`bridge.merge.hmm.transition_log_matrix`,
   :func:`bridge.merge.hmm.viterbi_align` - the HMM whose states are the
   reference sequence's views plus "lost" states (section 2, Figs. 2 and 3),
   and the Viterbi alignment of a query sequence against it.
3. :func:`bridge.merge.overlaps.similarity_matrix` - view-to-view similarity
   of two sequences in the BMM's reduced space (section 4.1, Fig. 6).
4. :func:`bridge.merge.overlaps.find_overlaps` - the overlap test (section
   4.2, Algorithm 4.1).
5. :func:`merge_pair`, :func:`merge_paths` (this module) - the merge that
   removes the overlap from the longer sequence (section 5), with the
   view-to-view correspondences; for several paths, pairwise.

Where the paper leaves a detail open, the choice made here is stated in the
docstring of the function that makes it. One extension is not in the paper
and is off by default: ``both_directions`` also aligns the query against the
reversed reference (the paper records forward and reverse runs of a path as
separate sequences instead).
"""
from __future__ import annotations

from typing import NamedTuple, Sequence

import networkx as nx
import numpy as np

from bridge.merge.bmm import BernoulliMixture, as_views, fit_bernoulli_mixture, view_kinds
from bridge.merge.hmm import HmmParams
from bridge.merge.overlaps import Overlap, OverlapParams, find_overlaps, true_runs


class ViewRef(NamedTuple):
    """View ``index`` of input sequence ``sequence``."""

    sequence: int
    index: int


class PairMerge(NamedTuple):
    """Two sequences merged (section 5).

    ``longer`` (0 or 1) is the sequence the overlap is removed from (the
    first on a tie); ``overlaps`` are in the shorter one's (query's) views.
    ``pieces`` is the merged map: the shorter sequence whole, then the pieces
    of the longer left after removing every overlapping segment (Fig. 5: a
    map is a collection of non-overlapping paths). ``correspondences`` maps
    each removed view that was aligned to a kept view onto it.
    """

    longer: int
    overlaps: tuple[Overlap, ...]
    pieces: tuple[tuple[ViewRef, ...], ...]
    correspondences: dict[ViewRef, ViewRef]

    @property
    def sequence(self) -> tuple[ViewRef, ...]:
        """The merged sequence: the pieces one after the other."""
        return tuple(v for piece in self.pieces for v in piece)

    @property
    def removed(self) -> tuple[ViewRef, ...]:
        """Views of the longer sequence removed as overlap, in order."""
        kept = set(self.sequence)
        return tuple(ViewRef(self.longer, i) for o in self.overlaps
                     for i in range(o.reference_start, o.reference_stop)
                     if ViewRef(self.longer, i) not in kept)


class MergeParams(NamedTuple):
    """Everything a merge is configured by. ``components`` is the number of
    BMM components; ``None`` means one per kind of view found by
    :func:`bridge.merge.bmm.view_kinds` with a radius of ``kind_radius``
    times the mean number of 1 bits per view (capped at ``max_components``)."""

    hmm: HmmParams = HmmParams()
    overlap: OverlapParams = OverlapParams()
    components: int | None = None
    kind_radius: float = 0.2
    max_components: int = 64
    prior: float = 0.05
    seed: int = 0
    both_directions: bool = False


def fit_views(sequences: Sequence[np.ndarray], params: MergeParams = MergeParams()) -> BernoulliMixture:
    """The BMM of the Feature Incidence Matrix of all given sequences together."""
    if not sequences:
        raise ValueError("need at least one view sequence")
    stacked = np.concatenate([as_views(s) for s in sequences], axis=0)
    if params.components is not None:
        return fit_bernoulli_mixture(stacked, params.components, seed=params.seed, prior=params.prior)
    radius = params.kind_radius * float(stacked.sum(axis=1).mean())
    leaders = view_kinds(stacked, radius, params.seed)[:params.max_components]
    return fit_bernoulli_mixture(stacked, len(leaders), seed=params.seed, prior=params.prior,
                                 initial=leaders)


def _pieces_without(n_views: int, sequence: int, removed: set[int]) -> list[tuple[ViewRef, ...]]:
    """The runs of a sequence's views that are not removed."""
    return [tuple(ViewRef(sequence, i) for i in range(a, b))
            for a, b in true_runs([i not in removed for i in range(n_views)])]


def merge_pair(first: np.ndarray, second: np.ndarray, params: MergeParams = MergeParams(),
               model: BernoulliMixture | None = None) -> PairMerge:
    """Find the overlap of two view sequences and remove it from the longer.

    The longer sequence is the HMM's reference and the shorter the query;
    ``model`` defaults to a BMM fitted to both (see :func:`fit_views`).
    """
    seqs = (as_views(first), as_views(second))
    if seqs[0].shape[1] != seqs[1].shape[1]:
        raise ValueError(f"the sequences have {seqs[0].shape[1]} and {seqs[1].shape[1]} features")
    if model is None:
        model = fit_views(seqs, params)
    longer = 0 if len(seqs[0]) >= len(seqs[1]) else 1
    shorter = 1 - longer
    overlaps = find_overlaps(model, seqs[longer], seqs[shorter], hmm=params.hmm,
                             params=params.overlap, both_directions=params.both_directions)
    removed = {i for o in overlaps for i in range(o.reference_start, o.reference_stop)}
    correspondences = {ViewRef(longer, r): ViewRef(shorter, q) for o in overlaps for q, r in o.pairs}
    pieces = [tuple(ViewRef(shorter, i) for i in range(len(seqs[shorter])))]
    pieces += _pieces_without(len(seqs[longer]), longer, removed)
    return PairMerge(longer, tuple(overlaps), tuple(pieces), correspondences)


class MergedMap(NamedTuple):
    """Several sequences merged pairwise.

    ``pairs[(a, b)]`` is the :class:`PairMerge` of sequences a < b, its
    ViewRefs renumbered to the input sequences. ``place_of`` names every view's
    place by the smallest ViewRef identified with it: views joined by
    correspondences, directly or through other sequences, are one place.
    ``kept`` are the views no merge removed, in input order.
    """

    pairs: dict[tuple[int, int], PairMerge]
    place_of: dict[ViewRef, ViewRef]
    kept: tuple[ViewRef, ...]


def _renumber(merge: PairMerge, names: tuple[int, int]) -> PairMerge:
    """A pair merge with sequence 0/1 renamed to the input sequences ``names``."""
    def ref(v: ViewRef) -> ViewRef:
        return ViewRef(names[v.sequence], v.index)
    return PairMerge(names[merge.longer], merge.overlaps,
                     tuple(tuple(ref(v) for v in piece) for piece in merge.pieces),
                     {ref(k): ref(v) for k, v in merge.correspondences.items()})


def _classes(views: list[ViewRef], links: list[tuple[ViewRef, ViewRef]]) -> dict[ViewRef, ViewRef]:
    """Union-find: each view mapped to the smallest view linked to it."""
    joined = nx.Graph()
    joined.add_nodes_from(views)
    joined.add_edges_from(links)
    return {v: min(c) for c in nx.connected_components(joined) for v in c}


def merge_paths(sequences: Sequence[np.ndarray], params: MergeParams = MergeParams()) -> MergedMap:
    """Merge every pair of sequences with one BMM fitted to all of them.

    The paper merges its sequences pairwise (section 5: "the overlapping
    segments are removed from the longer Reference Sequence"); so do we, on
    the original sequences, and a view is kept when no pair removed it.
    """
    seqs = [as_views(s) for s in sequences]
    if len({s.shape[1] for s in seqs}) > 1:
        raise ValueError("all sequences must have the same number of features")
    model = fit_views(seqs, params)
    pairs: dict[tuple[int, int], PairMerge] = {}
    for a in range(len(seqs)):
        for b in range(a + 1, len(seqs)):
            pairs[(a, b)] = _renumber(merge_pair(seqs[a], seqs[b], params, model), (a, b))
    views = [ViewRef(s, i) for s, seq in enumerate(seqs) for i in range(len(seq))]
    links = [(k, v) for m in pairs.values() for k, v in m.correspondences.items()]
    removed = {v for m in pairs.values() for v in m.removed}
    return MergedMap(pairs, _classes(views, links), tuple(v for v in views if v not in removed))
