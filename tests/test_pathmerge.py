"""Path merging from view sequences (bridge.merge.pathmerge, paper 003): the BMM fitted
by EM, the lost-state HMM and Viterbi, the overlap test, the merge, and the
LPM visit adapter (bridge.merge.features)."""
from __future__ import annotations

from itertools import permutations

import numpy as np
import pytest

from bridge.merge.bmm import BernoulliMixture, fit_bernoulli_mixture
from bridge.merge.features import FEATURE_LENGTH, features_from_observations, traces, view_sequences
from bridge.merge.hmm import (
    HmmParams,
    initial_log_probabilities,
    lost_state,
    transition_log_matrix,
    viterbi_align,
)
from bridge.merge.overlaps import find_overlaps, similarity_matrix
from bridge.merge.pathmerge import MergeParams, ViewRef, fit_views, merge_pair, merge_paths
from bridge.synthetic.acesgrid import aces_grid
from bridge.synthetic.graphrun import simulate
from bridge.synthetic.gridoffice import office

FEATURES = 60


def random_views(count: int, seed: int, density: float = 0.3) -> np.ndarray:
    """``count`` independent random binary views."""
    return np.random.default_rng(seed).random((count, FEATURES)) < density


def flip(views: np.ndarray, rate: float, seed: int) -> np.ndarray:
    """Views with each bit flipped with probability ``rate`` (sensor noise)."""
    return views ^ (np.random.default_rng(seed).random(views.shape) < rate)


# ------------------------------------------------------------------ the BMM
def test_em_recovers_known_mixture_parameters() -> None:
    rng = np.random.default_rng(7)
    true_weights = np.array([0.5, 0.3, 0.2])
    true_means = np.where(rng.random((3, 20)) < 0.5, 0.85, 0.1)
    labels = rng.choice(3, size=4000, p=true_weights)
    data = rng.random((4000, 20)) < true_means[labels]
    model = fit_bernoulli_mixture(data, 3, seed=1)
    assert model.converged
    order = min(permutations(range(3)),
                key=lambda p: np.abs(model.means[list(p)] - true_means).sum())
    assert np.abs(model.means[list(order)] - true_means).max() < 0.05
    assert np.abs(model.weights[list(order)] - true_weights).max() < 0.03


def test_em_never_takes_log_of_zero_on_constant_features() -> None:
    data = np.zeros((30, 8), dtype=bool)
    data[:15, 0] = True                       # every other feature is constant 0
    model = fit_bernoulli_mixture(data, 2, seed=0, prior=0.0)
    assert np.isfinite(model.log_likelihood)
    assert np.isfinite(model.component_log_likelihood(np.ones((1, 8), dtype=bool))).all()


def test_em_is_deterministic_under_a_seed() -> None:
    data = random_views(80, 3)
    a, b = fit_bernoulli_mixture(data, 5, seed=11), fit_bernoulli_mixture(data, 5, seed=11)
    assert np.array_equal(a.means, b.means) and np.array_equal(a.weights, b.weights)


def test_bad_views_are_rejected_with_a_message() -> None:
    with pytest.raises(ValueError, match="binary"):
        fit_bernoulli_mixture(np.array([[0, 2], [1, 0]]), 1)
    with pytest.raises(ValueError, match="2-D"):
        fit_bernoulli_mixture(np.zeros(5, dtype=bool), 1)
    model = fit_bernoulli_mixture(random_views(10, 0), 2)
    with pytest.raises(ValueError, match="features"):
        viterbi_align(model, random_views(5, 1), np.zeros((3, FEATURES + 1), dtype=bool))


# ------------------------------------------------------------ HMM, Viterbi
def test_transitions_are_stochastic_forward_only_and_lost_never_to_another_lost() -> None:
    k = 6
    trans = np.exp(transition_log_matrix(k, HmmParams(p_stay=0.05)))
    assert np.allclose(trans.sum(axis=1), 1.0)
    assert np.isclose(np.exp(initial_log_probabilities(k)).sum(), 1.0)
    for i in range(k + 1):
        for j in range(k + 1):
            if i != j:
                assert trans[lost_state(i, k), lost_state(j, k)] == 0.0
    for i in range(k):
        assert trans[i, :i].sum() == 0.0                          # never backwards
        assert trans[lost_state(i, k), :i].sum() == 0.0


def test_viterbi_finds_a_planted_alignment_with_a_lost_segment() -> None:
    reference = random_views(12, 1)
    unrelated = random_views(3, 2)
    query = np.concatenate([reference[2:5], unrelated, reference[7:10]])
    model = fit_views([reference, query], MergeParams())
    alignment = viterbi_align(model, reference, query)
    assert alignment.place_of == (2, 3, 4, -1, -1, -1, 7, 8, 9)
    assert all(s == lost_state(5, 12) for s in alignment.states[3:6])


# ------------------------------------------------------- overlap and merge
def planted() -> tuple[np.ndarray, np.ndarray]:
    """A 20-view reference and a 14-view noisy query whose views 3..9 are
    reference views 5..11; the rest of the query is unrelated."""
    reference = random_views(20, 1)
    unrelated = random_views(7, 2)
    query = np.concatenate([unrelated[:3], reference[5:12], unrelated[3:]])
    return reference, flip(query, 0.02, 3)


def test_similarity_is_high_on_the_planted_diagonal_and_low_elsewhere() -> None:
    reference, query = planted()
    model = fit_views([reference, query], MergeParams())
    sim = similarity_matrix(model, query, reference)
    assert sim.shape == (14, 20)
    diagonal = [sim[3 + i, 5 + i] for i in range(7)]
    assert min(diagonal) > 0.5
    assert sim[:3].max() < 0.5 and sim[10:].max() < 0.5


def test_overlap_test_detects_the_planted_overlap() -> None:
    reference, query = planted()
    model = fit_views([reference, query], MergeParams())
    (overlap,) = find_overlaps(model, reference, query)
    assert (overlap.query_start, overlap.query_stop) == (3, 10)
    assert (overlap.reference_start, overlap.reference_stop) == (5, 12)
    assert overlap.pairs == tuple((3 + i, 5 + i) for i in range(7))


def test_overlap_test_rejects_unrelated_sequences() -> None:
    for seed in range(5):
        first, second = random_views(20, 10 + seed), random_views(15, 50 + seed)
        model = fit_views([first, second], MergeParams())
        assert find_overlaps(model, first, second, both_directions=True) == []
        assert merge_pair(first, second).overlaps == ()


def test_merge_removes_exactly_the_overlap_from_the_longer_sequence() -> None:
    reference, query = planted()
    merged = merge_pair(query, reference)          # the longer one is the second argument
    assert merged.longer == 1
    assert merged.removed == tuple(ViewRef(1, i) for i in range(5, 12))
    assert merged.pieces == (tuple(ViewRef(0, i) for i in range(14)),
                             tuple(ViewRef(1, i) for i in range(5)),
                             tuple(ViewRef(1, i) for i in range(12, 20)))
    assert merged.correspondences == {ViewRef(1, 5 + i): ViewRef(0, 3 + i) for i in range(7)}
    assert len(merged.sequence) == 14 + 20 - 7


def test_reverse_overlap_needs_the_both_directions_extension() -> None:
    reference = random_views(16, 4)
    query = np.concatenate([random_views(2, 5), reference[9:3:-1], random_views(2, 6)])
    assert merge_pair(reference, query).overlaps == ()
    (overlap,) = merge_pair(reference, query, MergeParams(both_directions=True)).overlaps
    assert overlap.reversed
    assert (overlap.reference_start, overlap.reference_stop) == (4, 10)
    assert overlap.pairs == tuple((2 + i, 9 - i) for i in range(6))


def test_merge_is_deterministic_under_a_seed() -> None:
    reference, query = planted()
    params = MergeParams(seed=5, components=12)
    assert merge_pair(reference, query, params) == merge_pair(reference, query, params)


def test_merge_paths_joins_places_through_a_third_sequence() -> None:
    base = random_views(24, 8)
    a = base[0:10]
    b = np.concatenate([base[6:10], base[10:16]])      # overlaps a on base 6..9
    c = np.concatenate([random_views(3, 9), base[12:16]])  # overlaps b on base 12..15
    merged = merge_paths([a, b, c])
    assert merged.place_of[ViewRef(1, 0)] == ViewRef(0, 6)
    assert merged.place_of[ViewRef(2, 3)] == merged.place_of[ViewRef(1, 6)]
    assert merged.place_of[ViewRef(0, 0)] == ViewRef(0, 0)
    assert isinstance(fit_views([a, b]), BernoulliMixture)


# ------------------------------------------------------------- the adapter
def aces_run():
    """Two robots on ACES crossing the centre (place 4) from different sides,
    in unrelated odometry frames."""
    return simulate(aces_grid(), [[3, 4, 5, 2], [1, 4, 7, 6]], schedule="round_robin",
                    frames_deg=[0.0, 137.0], seed=2)


def test_adapter_gives_equal_views_of_one_place_from_different_directions() -> None:
    run = aces_run()
    centre = [v for v, p in enumerate(run.place_of) if p == 4]
    assert len(centre) == 2 and run.offset_of[centre[0]] != run.offset_of[centre[1]]
    a, b = (features_from_observations(run.obs, v) for v in centre)
    assert a.dtype == bool and a.shape == (FEATURE_LENGTH,)
    assert np.array_equal(a, b)
    corner = next(v for v, p in enumerate(run.place_of) if p == 2)
    assert not np.array_equal(a, features_from_observations(run.obs, corner))


def test_traces_and_view_sequences_follow_the_travels() -> None:
    run = aces_run()
    assert traces(run.obs) == [(0, 2, 4, 6), (1, 3, 5, 7)]
    seqs = view_sequences(run.obs)
    assert [s.visits for s in seqs] == traces(run.obs)
    assert seqs[0].views.shape == (4, FEATURE_LENGTH)


def test_adapter_rejects_a_visit_without_dstates() -> None:
    with pytest.raises(ValueError, match="no dstate"):
        features_from_observations(aces_run().obs, 99)



def test_two_robots_sharing_a_stretch_of_an_office_are_merged_on_it() -> None:
    """Robot A walks 0 -> 8 places; robot B comes in from another neighbour
    of A's 4th place, follows A's walk for five places and stops. Only the
    shared stretch may be merged, and only onto the right visits. (On the
    symmetric ACES floor this would be ill-posed: its views repeat.)"""
    world, route = office(4, 1)
    walk = route[:9]
    entry = next(q for q in world.neighbours(walk[3]) if q not in walk)
    run = simulate(world, [walk, [entry, *walk[3:8]]], frames_deg=[0.0, 71.0], seed=4)
    seqs = view_sequences(run.obs)
    merged = merge_paths([s.views for s in seqs])
    visit = {v: seqs[v.sequence].visits[v.index] for v in merged.place_of}
    same = {(visit[v], visit[p]) for v, p in merged.place_of.items() if v != p}
    assert all(run.place_of[a] == run.place_of[b] for a, b in same)
    assert {run.place_of[a] for a, _ in same} == set(walk[3:8])
