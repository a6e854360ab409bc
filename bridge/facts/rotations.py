"""Which rotations of a star's numbering make it another star, as axiom A1
reads it (asp/local.lp): one copy for the abducer's star sweep
(:func:`bridge.abduce.agreeing.star_rotations`) and the benchmarks that ask
whether two perceived stars agree (``benchmarks/bench_replay.py``
``same_star``, ``benchmarks/bench_revisits.py`` ``a1_turn``).

A star is a sequence of dstates in clockwise index order, each a triple
(law, reverse index or None, heading or None); the heading's unit is the
caller's (degrees in facts, radians in perception): only the ``turn``
function given compares them. :func:`star_triples` reads a perception Star
so.
"""
from __future__ import annotations

import operator
from collections.abc import Callable, Sequence

#: (law, reverse index or None, heading or None)
Triple = tuple


def star_triples(star) -> list[Triple]:
    """A perception Star's dstates as (law, reverse index, heading in radians)."""
    return [(d.law, d.reverse_index, d.heading_rad) for d in star.dstates]


def a1_rotations(t: Sequence[Triple], p: Sequence[Triple], *,
                 same_law: Callable[[str, str], bool] = operator.eq,
                 turn: Callable[[float, float], float] | None = None, tol: float = 0.0) -> list[int]:
    """The rotations R under which star ``t`` is star ``p``: t's dstate I is
    p's (I+R) mod K (the same number K > 0 of dstates), their laws alike
    (``same_law``), a dstate of t with a reverse mapped onto the rotated
    reverse, and, when ``turn`` is given (the unsigned difference of two
    angles in the triples' unit), every radial angle (from a dstate's
    heading to the next one's) within ``tol`` of its image's, unless a
    heading is unknown (None). Ascending R."""
    k = len(t)
    if k != len(p) or k == 0:
        return []
    out = []
    for r in range(k):
        q = [p[(i + r) % k] for i in range(k)]
        if any(not same_law(x[0], y[0]) or (x[1] is not None and (y[1] is None or (x[1] + r) % k != y[1]))
               for x, y in zip(t, q)):
            continue
        known = all(x[2] is not None and y[2] is not None for x, y in zip(t, q))
        if turn is not None and known and k > 1 and max(
                turn(t[i][2] - t[(i + 1) % k][2], q[i][2] - q[(i + 1) % k][2]) for i in range(k)) > tol:
            continue
        out.append(r)
    return out
