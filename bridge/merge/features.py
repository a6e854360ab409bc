"""Binary views of LPM-mode visits, and the view sequences of a fact file.

The path-merging method (paper 003, Ferreira, Dias and Santos, "Merging
topological maps for localisation in large environments", section 2) works on
*views*: each view is converted into a fixed-length binary vector, and the
views of a reference sequence form the Feature Incidence Matrix (FIM), one
row per view. Any producer of such rows can feed :mod:`bridge.merge.pathmerge`.

This module is the adapter that lets the method run on the very same traces as
the ASP abducer (SPEC section 1): one visit of :class:`bridge.facts.schema.Observations`
becomes one view. Its small-scale star gives the features, chosen so that
they do not depend on the direction of arrival (the dstates are numbered
from the arrival dstate, and headings are in an unrelated odometry frame per
trace), so two visits of one place give the same vector:

* the number of dstates K (one-hot, ``K >= MAX_DSTATES`` in the last bit);
* the multiset of control laws, as thermometer bits "at least c dstates have
  law L" for c = 1..:data:`MAX_LAW_COUNT`;
* the multiset of radial angles, the clockwise angle from each dstate to the
  next (SPEC A1: it needs no shared frame), in bins of :data:`ANGLE_BIN_DEG`
  centred on multiples of the bin width (so right angles sit mid-bin), again
  as thermometer bits "at least c gaps fall in bin b";
* the cyclic neighbourhood of each dstate: "some dstate with law L is followed
  clockwise by one with law L'" for every ordered pair of laws.

Each of these is a multiset over the cyclic order, hence invariant under the
rotation of the numbering; none uses a heading directly.
"""
from __future__ import annotations

from typing import NamedTuple, Sequence

import numpy as np

from bridge.facts.schema import CONTROL_LAWS, Observations

#: Control laws in a fixed order (the bit layout depends on it).
LAWS: tuple[str, ...] = tuple(sorted(CONTROL_LAWS))
#: Stars with this many dstates or more share the last "K" bit.
MAX_DSTATES = 8
#: Thermometer depth for law counts: bits for "at least 1 .. 4 dstates with law L".
MAX_LAW_COUNT = 4
#: Width of a radial-angle bin, degrees; bins are centred on multiples of it.
ANGLE_BIN_DEG = 15.0
#: Thermometer depth for radial-angle counts.
MAX_ANGLE_COUNT = 3

ANGLE_BINS = int(round(360.0 / ANGLE_BIN_DEG))
#: Length of every vector :func:`features_from_observations` returns.
FEATURE_LENGTH = (MAX_DSTATES + len(LAWS) * MAX_LAW_COUNT + ANGLE_BINS * MAX_ANGLE_COUNT
                  + len(LAWS) ** 2)


class ViewSequence(NamedTuple):
    """One trace as a sequence of views: its visits in travel order and the
    binary feature row of each (``views[i]`` belongs to ``visits[i]``)."""

    visits: tuple[int, ...]
    views: np.ndarray


def _star(obs: Observations, visit: int) -> tuple[list[str], list[int] | None]:
    """Control laws of ``visit`` by dstate index and its headings (None when absent)."""
    laws = {d.index: d.law for d in obs.dstates if d.visit == visit}
    if not laws:
        raise ValueError(f"visit {visit} has no dstate facts")
    if sorted(laws) != list(range(len(laws))):
        raise ValueError(f"visit {visit}: dstate indices {sorted(laws)} are not 0..K-1")
    unknown = sorted({law for law in laws.values() if law not in LAWS})
    if unknown:
        raise ValueError(f"visit {visit}: unknown control law(s) {unknown}")
    heads = {h.index: h.degrees for h in obs.headings if h.visit == visit}
    if heads and sorted(heads) != sorted(laws):
        raise ValueError(f"visit {visit}: headings given for dstates {sorted(heads)}, "
                         f"not for all of {sorted(laws)}")
    order = range(len(laws))
    return [laws[i] for i in order], ([heads[i] for i in order] if heads else None)


def radial_angles(headings: Sequence[int]) -> list[float]:
    """Clockwise angle (degrees) from each dstate to the next, in numbering order.

    Dstates are numbered clockwise, so headings (counter-clockwise degrees)
    decrease from one to the next; a single dstate has the full turn.
    """
    k = len(headings)
    if k == 1:
        return [360.0]
    return [float((headings[i] - headings[(i + 1) % k]) % 360) for i in range(k)]


def _thermometer(counts: np.ndarray, depth: int) -> np.ndarray:
    """Bits "count >= c" for c = 1..depth, for every entry of ``counts``."""
    levels = np.arange(1, depth + 1)
    return (counts[:, None] >= levels[None, :]).reshape(-1)


def features_from_star(laws: Sequence[str], headings: Sequence[int] | None) -> np.ndarray:
    """The rotation-invariant binary view of one star (see the module docstring)."""
    k = len(laws)
    size_bits = np.zeros(MAX_DSTATES, dtype=bool)
    size_bits[min(k, MAX_DSTATES) - 1] = True
    law_index = [LAWS.index(law) for law in laws]
    law_bits = _thermometer(np.bincount(law_index, minlength=len(LAWS)), MAX_LAW_COUNT)
    angle_counts = np.zeros(ANGLE_BINS, dtype=int)
    if headings is not None:
        for gap in radial_angles(headings):
            angle_counts[int(np.floor(gap / ANGLE_BIN_DEG + 0.5)) % ANGLE_BINS] += 1
    angle_bits = _thermometer(angle_counts, MAX_ANGLE_COUNT)
    pair_bits = np.zeros((len(LAWS), len(LAWS)), dtype=bool)
    for i in range(k):
        pair_bits[law_index[i], law_index[(i + 1) % k]] = True
    return np.concatenate([size_bits, law_bits, angle_bits, pair_bits.reshape(-1)])


def features_from_observations(obs: Observations, visit: int) -> np.ndarray:
    """The binary view (length :data:`FEATURE_LENGTH`) of one LPM-mode visit.

    Raises ValueError when the visit has no dstates, unknown control laws or
    headings for only some of its dstates.
    """
    laws, headings = _star(obs, visit)
    return features_from_star(laws, headings)


def traces(obs: Observations) -> list[tuple[int, ...]]:
    """The traces of a fact file (SPEC section 1): chains of visits joined by
    travels, each starting at a visit no travel arrives at, in order of their
    first visit."""
    visits = obs.visits()
    following = {t.visit: t.to_visit for t in obs.travels}
    arrived = set(following.values())
    out = []
    for start in (v for v in visits if v not in arrived):
        chain = [start]
        while chain[-1] in following:
            chain.append(following[chain[-1]])
            if len(chain) > len(visits):
                raise ValueError(f"the travels from visit {start} form a cycle")
        out.append(tuple(chain))
    return out


def view_sequences(obs: Observations) -> list[ViewSequence]:
    """Every trace of ``obs`` with the binary view of each of its visits."""
    return [ViewSequence(chain, np.array([features_from_observations(obs, v) for v in chain]))
            for chain in traces(obs)]
