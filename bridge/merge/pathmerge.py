"""Merging paths from view sequences (paper 003: Ferreira, Dias and Santos,
"Merging topological maps for localisation in large environments").

A robot's path is its sequence of views, each a fixed-length binary vector
(a numpy bool array, one row per view; :mod:`bridge.merge.features` turns
LPM-mode visits into such rows). Two paths are merged by finding the parts
where they overlap and removing the overlap from the longer one. Read top to
bottom:

1. :func:`fit_bernoulli_mixture` - the Bernoulli mixture model (BMM) of the
   Feature Incidence Matrix, fitted by EM (section 2).
2. :func:`transition_log_matrix`, :func:`viterbi_align` - the HMM whose states
   are the reference sequence's views plus "lost" states (section 2, Figs. 2
   and 3), and the Viterbi alignment of a query sequence against it.
3. :func:`similarity_matrix` - view-to-view similarity of two sequences in the
   BMM's reduced space (section 4.1, Fig. 6).
4. :func:`find_overlaps` - the overlap test (section 4.2, Algorithm 4.1).
5. :func:`merge_pair`, :func:`merge_paths` - the merge that removes the
   overlap from the longer sequence (section 5), with the view-to-view
   correspondences; for several paths, pairwise.

Where the paper leaves a detail open, the choice made here is stated in the
docstring of the function that makes it. One extension is not in the paper
and is off by default: ``both_directions`` also aligns the query against the
reversed reference (the paper records forward and reverse runs of a path as
separate sequences instead).
"""
from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

#: Bernoulli means are kept in [EPS, 1 - EPS] so that no log is ever log(0).
EPS = 1e-6


# ============================================================ 1. the BMM (EM)
class BernoulliMixture(NamedTuple):
    """A mixture of M product-Bernoulli components over D binary features.

    ``weights`` (M,) sum to 1, ``means`` (M, D) are each feature's probability
    of being 1 in each component, within [EPS, 1 - EPS].
    """

    weights: np.ndarray
    means: np.ndarray
    log_likelihood: float
    iterations: int
    converged: bool

    def component_log_likelihood(self, views: np.ndarray) -> np.ndarray:
        """(N, M): log p(view | component) for every view and component."""
        x = _as_views(views, self.means.shape[1]).astype(float)
        return x @ np.log(self.means).T + (1.0 - x) @ np.log1p(-self.means).T

    def log_posterior(self, views: np.ndarray) -> np.ndarray:
        """(N, M): log p(component | view), the view in the reduced space."""
        joint = self.component_log_likelihood(views) + np.log(self.weights)
        return joint - _logsumexp(joint, axis=1)[:, None]

    def log_marginal(self, views: np.ndarray) -> np.ndarray:
        """(N,): log p(view) under the whole mixture."""
        return _logsumexp(self.component_log_likelihood(views) + np.log(self.weights), axis=1)


def _as_views(views: np.ndarray, length: int | None = None) -> np.ndarray:
    """``views`` as a 2-D bool array (N views x D features), checked."""
    arr = np.asarray(views)
    if arr.ndim != 2:
        raise ValueError(f"views must be a 2-D array (one row per view), got shape {arr.shape}")
    if arr.dtype != bool:
        if not np.isin(arr, (0, 1)).all():
            raise ValueError("views must be binary (0/1 or bool)")
        arr = arr.astype(bool)
    if length is not None and arr.shape[1] != length:
        raise ValueError(f"views have {arr.shape[1]} features, the model has {length}")
    return arr


def _logsumexp(a: np.ndarray, axis: int) -> np.ndarray:
    """log(sum(exp(a))) along ``axis``, stable, -inf for an all -inf slice."""
    top = np.max(a, axis=axis, keepdims=True)
    top = np.where(np.isfinite(top), top, 0.0)
    with np.errstate(divide="ignore"):
        return np.squeeze(top, axis=axis) + np.log(np.sum(np.exp(a - top), axis=axis))


def _m_step(x: np.ndarray, resp: np.ndarray, prior: float) -> tuple[np.ndarray, np.ndarray]:
    """New weights and means from responsibilities; ``prior`` is a symmetric
    Beta pseudo-count on every mean (a MAP estimate: no 0 or 1 from few views)."""
    nk = resp.sum(axis=0)
    weights = (nk + 1e-10) / (nk.sum() + 1e-10 * len(nk))
    means = (resp.T @ x + prior) / (nk[:, None] + 2.0 * prior)
    return weights, np.clip(means, EPS, 1.0 - EPS)


def _initial_means(x: np.ndarray, n_components: int, prior: float,
                   rng: np.random.Generator) -> np.ndarray:
    """Means started at distinct views picked at random (repeated views only
    when there are fewer distinct views than components), lightly smoothed."""
    distinct = np.unique(x, axis=0)
    replace = len(distinct) < n_components
    rows = distinct[rng.choice(len(distinct), size=n_components, replace=replace)]
    return _smoothed(rows.astype(float), prior)


def _smoothed(rows: np.ndarray, prior: float) -> np.ndarray:
    """Binary centres pulled off 0 and 1, as starting means."""
    smooth = max(prior, 0.01)
    return np.clip((rows + smooth) / (1.0 + 2.0 * smooth), EPS, 1.0 - EPS)


def view_kinds(views: np.ndarray, radius: float, seed: int = 0) -> np.ndarray:
    """Leader clustering of the distinct views: visit them in a seeded random
    order and start a new kind at every view farther than ``radius`` bits
    (Hamming) from all kinds so far. The leaders, one row per kind, serve as
    the number of BMM components and their starting means, so that views a
    few noisy bits apart start in one component."""
    distinct = np.unique(_as_views(views), axis=0)
    leaders: list[np.ndarray] = []
    for i in np.random.default_rng(seed).permutation(len(distinct)):
        row = distinct[i]
        if all(np.count_nonzero(row ^ lead) > radius for lead in leaders):
            leaders.append(row)
    return np.array(leaders)


def _run_em(x: np.ndarray, means: np.ndarray, prior: float, max_iter: int,
            tol: float) -> BernoulliMixture:
    """EM from the given means until the log-likelihood gains less than ``tol``."""
    weights = np.full(len(means), 1.0 / len(means))
    previous = -np.inf
    for iteration in range(1, max_iter + 1):
        model = BernoulliMixture(weights, means, previous, iteration, False)
        joint = model.component_log_likelihood(x) + np.log(weights)
        total = _logsumexp(joint, axis=1)
        likelihood = float(total.sum())
        resp = np.exp(joint - total[:, None])
        weights, means = _m_step(x, resp, prior)
        if likelihood - previous < tol * max(1.0, abs(likelihood)):
            return BernoulliMixture(weights, means, likelihood, iteration, True)
        previous = likelihood
    return BernoulliMixture(weights, means, previous, max_iter, False)


def fit_bernoulli_mixture(views: np.ndarray, n_components: int, *, seed: int = 0,
                          restarts: int = 3, prior: float = 0.01, max_iter: int = 200,
                          tol: float = 1e-7, initial: np.ndarray | None = None) -> BernoulliMixture:
    """Fit a BMM to the Feature Incidence Matrix ``views`` by EM (section 2).

    ``restarts`` runs from different random starts (all drawn from
    ``numpy.random.default_rng(seed)``, so the result is deterministic) and
    the one with the highest log-likelihood is kept. ``initial`` (M x D
    binary) replaces the first random start by these centres.
    """
    x = _as_views(views).astype(float)
    if len(x) == 0:
        raise ValueError("cannot fit a mixture to zero views")
    if not 1 <= n_components:
        raise ValueError(f"n_components must be at least 1, got {n_components}")
    if prior < 0 or restarts < 1:
        raise ValueError(f"need prior >= 0 and restarts >= 1, got {prior} and {restarts}")
    if initial is not None and _as_views(initial, x.shape[1]).shape[0] != n_components:
        raise ValueError(f"initial has {len(initial)} centres, n_components is {n_components}")
    rng = np.random.default_rng(seed)
    best: BernoulliMixture | None = None
    for attempt in range(restarts):
        if attempt == 0 and initial is not None:
            start = _smoothed(np.asarray(initial, dtype=float), prior)
        else:
            start = _initial_means(x, n_components, prior, rng)
        model = _run_em(x, start, prior, max_iter, tol)
        if best is None or model.log_likelihood > best.log_likelihood:
            best = model
    assert best is not None
    return best


# ================================================= 2. the HMM and Viterbi
class HmmParams(NamedTuple):
    """Transition model of the HMM (section 2; the paper defers the numbers to
    its ref. 17, so these are ours).

    ``p_lost``: from a place, probability of leaving the reference into the
    next lost state. ``p_stay``: of staying at the same place (two views of
    one place in a row). ``p_stay_lost``: of remaining lost. ``skip_decay``:
    from a place, moving forward by d places has weight
    ``skip_decay ** (d - 1)``, so the next place is the likeliest. A lost
    robot knows nothing of where it is: from a lost state every later place is
    equally likely. ``p_start_lost``: probability that the query
    starts lost (in lost state 0); the rest is spread evenly over the places.
    """

    p_lost: float = 0.1
    p_stay: float = 0.0
    p_stay_lost: float = 0.6
    skip_decay: float = 0.05
    p_start_lost: float = 0.5

    def check(self) -> None:
        """ValueError naming the first parameter outside its range."""
        for name in ("p_lost", "p_stay", "p_stay_lost", "p_start_lost"):
            value = getattr(self, name)
            if not 0.0 <= value < 1.0:
                raise ValueError(f"HmmParams.{name} must be in [0, 1), got {value}")
        if self.p_lost + self.p_stay >= 1.0:
            raise ValueError("HmmParams: p_lost + p_stay must be below 1")
        if not 0.0 < self.skip_decay <= 1.0:
            raise ValueError(f"HmmParams.skip_decay must be in (0, 1], got {self.skip_decay}")


def place_state(k: int) -> int:
    """HMM state index of reference place k (states: places 0..K-1, then lost 0..K)."""
    return k


def lost_state(i: int, n_places: int) -> int:
    """HMM state index of lost state i: lost i sits just before place i, so
    lost 0 is "never localised" and lost K is "left after the last place"."""
    return n_places + i


def _forward_weights(count: int, decay: float, first_power: int) -> np.ndarray:
    """Geometric weights ``decay ** (first_power + d)`` for d = 0..count-1, summing to 1."""
    w = decay ** (first_power + np.arange(count, dtype=float))
    return w / w.sum()


def transition_log_matrix(n_places: int, params: HmmParams = HmmParams()) -> np.ndarray:
    """(S, S) log transition probabilities, S = 2K + 1 (Figs. 2 and 3).

    From place i: to a later place k > i, to lost i + 1, or (``p_stay``)
    stay. From lost i: stay lost, or to any place k >= i (the paper's "from
    P_Lost_i to any node further down", evenly). Never from one lost state to another
    and never backwards. Our reading: a lost state may repeat (a lost stretch
    of several views); lost K, after the last place, is absorbing. Forbidden
    moves are -inf.
    """
    params.check()
    if n_places < 1:
        raise ValueError("the reference sequence needs at least one view")
    k = n_places
    prob = np.zeros((2 * k + 1, 2 * k + 1))
    for i in range(k):
        later = k - i - 1
        lost_next = lost_state(i + 1, k)
        prob[place_state(i), place_state(i)] = params.p_stay
        if later:
            prob[place_state(i), place_state(i + 1):place_state(k)] = (
                (1.0 - params.p_lost - params.p_stay) * _forward_weights(later, params.skip_decay, 0))
            prob[place_state(i), lost_next] = params.p_lost
        else:
            prob[place_state(i), lost_next] = 1.0 - params.p_stay
    for i in range(k):
        prob[lost_state(i, k), lost_state(i, k)] = params.p_stay_lost
        prob[lost_state(i, k), place_state(i):place_state(k)] = (
            (1.0 - params.p_stay_lost) / (k - i))
    prob[lost_state(k, k), lost_state(k, k)] = 1.0
    with np.errstate(divide="ignore"):
        return np.log(prob)


def initial_log_probabilities(n_places: int, params: HmmParams = HmmParams()) -> np.ndarray:
    """(S,) log start probabilities: lost 0 or, evenly, any place."""
    start = np.zeros(2 * n_places + 1)
    start[:n_places] = (1.0 - params.p_start_lost) / n_places
    start[lost_state(0, n_places)] = params.p_start_lost
    with np.errstate(divide="ignore"):
        return np.log(start)


def emission_log_matrix(model: BernoulliMixture, reference: np.ndarray,
                        query: np.ndarray) -> np.ndarray:
    """(T, S) log p(query view t | state s) (section 2).

    Place k emits through its reference view's place in the reduced space:
    p(x | P_k) = sum_m p(m | reference view k) p(x | m). A lost state has no
    view of its own; the paper makes it "a uniform distribution over the K
    original views" - here, over the mixture's components, i.e. the BMM's
    marginal p(x): a view unlike every reference view (a component with no
    reference member) is likelier lost than at any place. Fit the BMM to the
    views of both sequences so such components exist.
    """
    comp = model.component_log_likelihood(query)            # (T, M)
    ref_post = model.log_posterior(reference)                # (K, M)
    places = _logsumexp(comp[:, None, :] + ref_post[None, :, :], axis=2)  # (T, K)
    lost = np.repeat(model.log_marginal(query)[:, None], len(reference) + 1, axis=1)
    return np.concatenate([places, lost], axis=1)


class Alignment(NamedTuple):
    """Viterbi alignment of a query against a reference of ``n_places`` views.

    ``states[t]`` is the HMM state of query view t; ``place_of[t]`` the
    reference view it is aligned to, or -1 when lost.
    """

    states: tuple[int, ...]
    place_of: tuple[int, ...]
    log_probability: float
    n_places: int


def viterbi(log_start: np.ndarray, log_trans: np.ndarray, log_emit: np.ndarray) -> tuple[list[int], float]:
    """Most probable state sequence of an HMM (all arguments in log space)."""
    steps, states = log_emit.shape
    if log_trans.shape != (states, states) or log_start.shape != (states,):
        raise ValueError("viterbi: start, transition and emission shapes disagree")
    score = log_start + log_emit[0]
    back = np.zeros((steps, states), dtype=int)
    for t in range(1, steps):
        cand = score[:, None] + log_trans                     # (from, to)
        back[t] = np.argmax(cand, axis=0)
        score = cand[back[t], np.arange(states)] + log_emit[t]
    path = [int(np.argmax(score))]
    best = float(score[path[0]])
    for t in range(steps - 1, 0, -1):
        path.append(int(back[t, path[-1]]))
    return path[::-1], best


def viterbi_align(model: BernoulliMixture, reference: np.ndarray, query: np.ndarray,
                  params: HmmParams = HmmParams()) -> Alignment:
    """Align ``query`` against ``reference`` with the lost-state HMM (section 2)."""
    reference = _as_views(reference, model.means.shape[1])
    query = _as_views(query, model.means.shape[1])
    if len(query) == 0:
        raise ValueError("the query sequence has no views")
    k = len(reference)
    states, logp = viterbi(initial_log_probabilities(k, params),
                           transition_log_matrix(k, params),
                           emission_log_matrix(model, reference, query))
    return Alignment(tuple(states), tuple(s if s < k else -1 for s in states), logp, k)


# ============================================== 3. the similarity matrix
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


# ============================================ 4. the overlap test (Alg. 4.1)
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


def _runs(flags: Sequence[bool]) -> list[tuple[int, int]]:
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
    for start, stop in _runs(covered):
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


# ===================================================== 5. the merge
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
    :func:`view_kinds` with a radius of ``kind_radius`` times the mean number
    of 1 bits per view (capped at ``max_components``)."""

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
    stacked = np.concatenate([_as_views(s) for s in sequences], axis=0)
    if params.components is not None:
        return fit_bernoulli_mixture(stacked, params.components, seed=params.seed, prior=params.prior)
    radius = params.kind_radius * float(stacked.sum(axis=1).mean())
    leaders = view_kinds(stacked, radius, params.seed)[:params.max_components]
    return fit_bernoulli_mixture(stacked, len(leaders), seed=params.seed, prior=params.prior,
                                 initial=leaders)


def _pieces_without(n_views: int, sequence: int, removed: set[int]) -> list[tuple[ViewRef, ...]]:
    """The runs of a sequence's views that are not removed."""
    return [tuple(ViewRef(sequence, i) for i in range(a, b))
            for a, b in _runs([i not in removed for i in range(n_views)])]


def merge_pair(first: np.ndarray, second: np.ndarray, params: MergeParams = MergeParams(),
               model: BernoulliMixture | None = None) -> PairMerge:
    """Find the overlap of two view sequences and remove it from the longer.

    The longer sequence is the HMM's reference and the shorter the query;
    ``model`` defaults to a BMM fitted to both (see :func:`fit_views`).
    """
    seqs = (_as_views(first), _as_views(second))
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
    parent = {v: v for v in views}

    def find(v: ViewRef) -> ViewRef:
        while parent[v] != v:
            parent[v] = parent[parent[v]]
            v = parent[v]
        return v

    for a, b in links:
        ra, rb = find(a), find(b)
        if ra != rb:
            parent[max(ra, rb)] = min(ra, rb)
    return {v: find(v) for v in views}


def merge_paths(sequences: Sequence[np.ndarray], params: MergeParams = MergeParams()) -> MergedMap:
    """Merge every pair of sequences with one BMM fitted to all of them.

    The paper merges its sequences pairwise (section 5: "the overlapping
    segments are removed from the longer Reference Sequence"); so do we, on
    the original sequences, and a view is kept when no pair removed it.
    """
    seqs = [_as_views(s) for s in sequences]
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
