"""The lost-state HMM of path merging and its Viterbi alignment (paper 003,
section 2, Figs. 2 and 3).

The HMM's states are the reference sequence's views ("places") plus "lost"
states between them; it emits through the BMM (:mod:`bridge.merge.bmm`).
:func:`viterbi_align` aligns a query sequence against a reference.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

from bridge.merge.bmm import BernoulliMixture, as_views, logsumexp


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
    places = logsumexp(comp[:, None, :] + ref_post[None, :, :], axis=2)  # (T, K)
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
    reference = as_views(reference, model.means.shape[1])
    query = as_views(query, model.means.shape[1])
    if len(query) == 0:
        raise ValueError("the query sequence has no views")
    k = len(reference)
    states, logp = viterbi(initial_log_probabilities(k, params),
                           transition_log_matrix(k, params),
                           emission_log_matrix(model, reference, query))
    return Alignment(tuple(states), tuple(s if s < k else -1 for s in states), logp, k)
