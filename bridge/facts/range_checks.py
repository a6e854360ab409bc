"""Bounds on the integers of a fact file, so that no product the encoding
forms can leave clingo's 32-bit integers (clingo wraps silently: a map that
exists would be reported as none, or the other way round).

The products, with the bounds below and the constants' own ranges:

- A6 (``asp/metrical.lp``): ``|L-M| * 200`` and ``len_rel * (L + M + |L-M|)``
  = ``len_rel * 2 * max(L, M)``; with L, M <= :data:`MAX_TRAVEL_CM` = 10^7 cm
  (100 km) the first is at most 2 * 10^9 and the second too while
  ``len_rel <= 100`` (a percentage), both below 2^31 - 1 = 2147483647.
- A7: ``head_drift * head_drift * N`` with N, the travels between two visits,
  below :data:`MAX_VISIT` = 10^5: at most 2^31 - 1 while ``head_drift <= 146``.
- causal.lp: ``2 * U + Y`` over visits U and dstates Y: at most 2 * 10^5 + 359.

A star has at most 360 dstates (:data:`MAX_DSTATE` = 359): they have
pairwise different integer headings 0..359. Larger literals than 2^31 - 1
never get here: :func:`bridge.facts.syntax.check_integers` rejects them in
the text, with their line.
"""
from __future__ import annotations

from bridge.facts.findings import Found, finding
from bridge.facts.schema import Observations

#: Largest visit (and view-mode step) number a fact file may use.
MAX_VISIT = 100_000
#: Largest dstate index (a star has at most 360 dstates, one per degree).
MAX_DSTATE = 359
#: Longest travel, cm (100 km).
MAX_TRAVEL_CM = 10_000_000

_VISIT_FIELDS = {"visit", "to_visit", "earlier", "later", "step"}
_DSTATE_FIELDS = {"index", "first", "second", "dstate", "arrival"}
#: The check kind (error order) of each record type.
_KIND = {"Dstate": "dstate", "Reverse": "reverse", "Travel": "travel",
         "TravelLength": "travel_length", "Heading": "heading", "LooksSame": "visits", "Coincide": "visits",
         "LooksDifferent": "visits", "View": "view", "Act": "act"}


def _bound_problem(name: str, value) -> str | None:
    if not isinstance(value, int):
        return None
    if name in _VISIT_FIELDS and not 0 <= value <= MAX_VISIT:
        return f"{name.replace('_', ' ')} {value} is outside 0..{MAX_VISIT}, the visits a fact file may number"
    if name in _DSTATE_FIELDS and not 0 <= value <= MAX_DSTATE:
        return f"dstate {value} is outside 0..{MAX_DSTATE} (a star has at most 360 dstates)"
    if name == "cm" and value > MAX_TRAVEL_CM:
        return (f"the length {value} cm is beyond {MAX_TRAVEL_CM} cm (100 km), the longest "
                "travel the encoding's 32-bit arithmetic (A6) compares safely")
    return None


def range_errors(obs: Observations) -> list[Found]:
    """One error per fact with an integer outside its bound (module doc)."""
    found: list[Found] = []
    for fact in obs.facts():
        for name, value in zip(type(fact)._fields, fact):
            problem = _bound_problem(name, value)
            if problem:
                found.append(finding(_KIND[type(fact).__name__], fact, problem))
                break
    return found
