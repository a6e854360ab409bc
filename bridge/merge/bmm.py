"""The Bernoulli mixture model (BMM) of path merging (paper 003, section 2).

A view is a fixed-length binary vector; the Feature Incidence Matrix (one row
per view) is modelled as a mixture of product-Bernoulli components fitted by
EM (:func:`fit_bernoulli_mixture`). A view's posterior over the components is
its place in the BMM's reduced space, which the HMM (:mod:`bridge.merge.hmm`)
and the similarity matrix (:mod:`bridge.merge.overlaps`) work in.
"""
from __future__ import annotations

from typing import NamedTuple

import numpy as np

#: Bernoulli means are kept in [EPS, 1 - EPS] so that no log is ever log(0).
EPS = 1e-6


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
        x = as_views(views, self.means.shape[1]).astype(float)
        return x @ np.log(self.means).T + (1.0 - x) @ np.log1p(-self.means).T

    def log_posterior(self, views: np.ndarray) -> np.ndarray:
        """(N, M): log p(component | view), the view in the reduced space."""
        joint = self.component_log_likelihood(views) + np.log(self.weights)
        return joint - logsumexp(joint, axis=1)[:, None]

    def log_marginal(self, views: np.ndarray) -> np.ndarray:
        """(N,): log p(view) under the whole mixture."""
        return logsumexp(self.component_log_likelihood(views) + np.log(self.weights), axis=1)


def as_views(views: np.ndarray, length: int | None = None) -> np.ndarray:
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


def logsumexp(a: np.ndarray, axis: int) -> np.ndarray:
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
    distinct = np.unique(as_views(views), axis=0)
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
        total = logsumexp(joint, axis=1)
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
    x = as_views(views).astype(float)
    if len(x) == 0:
        raise ValueError("cannot fit a mixture to zero views")
    if not 1 <= n_components:
        raise ValueError(f"n_components must be at least 1, got {n_components}")
    if prior < 0 or restarts < 1:
        raise ValueError(f"need prior >= 0 and restarts >= 1, got {prior} and {restarts}")
    if initial is not None and as_views(initial, x.shape[1]).shape[0] != n_components:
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
