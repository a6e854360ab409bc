"""Fact-file checks of the stars (SPEC section 1): visit numbering, dstates,
reverses and headings, with the clockwise rule."""
from __future__ import annotations

from typing import Sequence

from bridge.facts.findings import Found, Stars, counted, finding, grouped_by, listed, unique, written
from bridge.facts.schema import CONTROL_LAWS, Dstate, Heading, Reverse


def clockwise_violation(degrees: Sequence[int]) -> int | None:
    """The first index whose heading breaks the clockwise numbering, or None.

    ``degrees[i]`` is the heading of dstate i (counter-clockwise degrees, all
    different). Clockwise numbering means the headings decrease from one
    dstate to the next modulo 360. Precisely: let ``a[i] = (h[0] - h[i]) mod
    360`` be the clockwise angle from dstate 0 to dstate i; the numbering is
    clockwise iff ``a[1] < a[2] < ... < a[K-1]``. Equivalently, going around the
    dstates in index order (i = 0..K-1, back to 0), the clockwise steps
    ``(h[i] - h[i+1]) mod 360`` sum to exactly 360 (one turn; a wrong order
    winds around more than once). The index returned is the first i with
    ``a[i] < a[i-1]``. With K <= 2 every order is clockwise.
    """
    angles = [(degrees[0] - h) % 360 for h in degrees]
    for i in range(2, len(angles)):
        if angles[i] < angles[i - 1]:
            return i
    return None


def visit_numbering_errors(dstates: Sequence[Dstate]) -> list[Found]:
    """Visits are numbered 0, 1, 2, ... without gaps."""
    first_fact = {v[0]: facts[0] for v, facts in sorted(grouped_by(unique(dstates), 0).items())}
    visits = sorted(first_fact)
    expected = range(len(visits))
    missing = [v for v in expected if v not in first_fact]
    gap = f"; visit {listed(missing)} has no dstates" if missing else ""
    return [finding("visits", first_fact[v],
                   f"visit {v} is out of place: visits must be numbered 0, 1, 2, ... without "
                   f"gaps, but the {counted(len(visits), 'visit')} here are numbered "
                   f"{listed(visits)}{gap}")
            for v in visits if v not in expected]


def dstate_errors(dstates: Sequence[Dstate]) -> list[Found]:
    """Index gaps, two control laws for one dstate, unknown control laws."""
    found: list[Found] = []
    for (visit,), facts in sorted(grouped_by(unique(dstates), 0).items()):
        found += _index_errors(visit, facts)
        found += _two_law_errors(facts)
    found += [finding("dstate", d, f"unknown control law {d.law}; the control laws are "
                     + ", ".join(sorted(CONTROL_LAWS)))
              for d in unique(dstates) if d.law not in CONTROL_LAWS]
    return found


def _index_errors(visit: int, facts: Sequence[Dstate]) -> list[Found]:
    """The indices of a visit with K distinct indices must be exactly 0..K-1."""
    first_fact = {d.index: d for d in reversed(facts)}
    indices = sorted(first_fact)
    count = len(indices)
    missing = [i for i in range(count) if i not in first_fact]
    gap = f"; index {listed(missing)} is missing" if missing else ""
    return [finding("dstate", first_fact[i],
                   f"index {i} is out of place: the {counted(count, 'dstate')} of visit "
                   f"{visit} must be numbered 0..{count - 1}, but they are numbered "
                   f"{listed(indices)}{gap}")
            for i in indices if not 0 <= i < count]


def _two_law_errors(facts: Sequence[Dstate]) -> list[Found]:
    """The same index given again with another law (clingo merges identical facts)."""
    found = []
    for (_, index), same in sorted(grouped_by(facts, 0, 1).items()):
        for extra in same[1:]:
            found.append(finding(
                "dstate", extra,
                f"dstate {index} of visit {extra.visit} is given twice (a repeated index), "
                f"with two control laws: {written(same[0])} and {written(extra)}; "
                "a dstate has exactly one control law"))
    return found


# --------------------------------------------------------------------------
# reverse
# --------------------------------------------------------------------------

def reverse_errors(reverses: Sequence[Reverse], stars: Stars) -> list[Found]:
    """Unknown dstates, self-reverses, missing, asymmetric and multiple partners."""
    found: list[Found] = []
    valid: list[Reverse] = []
    for r in reverses:
        unknown = [i for i in (r.first, r.second) if not stars.has(r.visit, i)]
        if unknown:
            found.append(finding("reverse", r, stars.no_such_dstate(r.visit, unknown[0])))
        elif r.first == r.second:
            found.append(finding("reverse", r, f"dstate {r.first} is given as its own reverse; "
                                "the two directions of a fragment are two different dstates"))
        else:
            valid.append(r)
    found += _asymmetry_errors(valid)
    found += _several_partner_errors(valid, stars)
    found += _missing_reverse_errors(reverses, stars)
    return found


def _asymmetry_errors(reverses: Sequence[Reverse]) -> list[Found]:
    """Every ``reverse(V,I,J)`` needs ``reverse(V,J,I)``."""
    given = set(reverses)
    return [finding("reverse", r, f"its mirror {written(Reverse(r.visit, r.second, r.first))} "
                   "is missing; reverse facts must be symmetric")
            for r in reverses if Reverse(r.visit, r.second, r.first) not in given]


def _several_partner_errors(reverses: Sequence[Reverse], stars: Stars) -> list[Found]:
    """A dstate has exactly one reverse; reported once per dstate, on its second partner."""
    given = set(reverses)
    found = []
    for (visit, index), partners in sorted(stars.partners.items()):
        if len(partners) < 2:
            continue
        second = Reverse(visit, index, partners[1])
        fact = second if second in given else Reverse(visit, partners[1], index)
        found.append(finding("reverse", fact,
                            f"dstate {index} of visit {visit} has several reverses "
                            f"({listed(partners)}); each dstate has exactly one"))
    return found


def _missing_reverse_errors(reverses: Sequence[Reverse], stars: Stars) -> list[Found]:
    """Every dstate appears in some reverse fact (its partner is given)."""
    mentioned = {(r.visit, i) for r in reverses for i in (r.first, r.second)}
    return [finding("reverse", Dstate(visit, index, stars.laws[(visit, index)]),
                   f"no reverse fact gives the reverse of dstate {index} of visit {visit}; "
                   "every dstate has one (the other direction of its fragment)")
            for visit, index in sorted(stars.laws) if (visit, index) not in mentioned]


def heading_errors(headings: Sequence[Heading], stars: Stars) -> list[Found]:
    """Range, existing dstates, one per dstate, all or none, distinct, clockwise."""
    found: list[Found] = []
    known: list[Heading] = []
    for h in headings:
        if not stars.has(h.visit, h.index):
            found.append(finding("heading", h, "it is the heading of a dstate that does not "
                                "exist: " + stars.no_such_dstate(h.visit, h.index)))
            continue
        if not 0 <= h.degrees <= 359:
            found.append(finding("heading", h, f"the heading {h.degrees} is outside "
                                "0..359 degrees"))
        known.append(h)
    for (visit,), facts in sorted(grouped_by(known, 0).items()):
        found += _visit_heading_errors(visit, facts, stars)
    return found


def _visit_heading_errors(visit: int, facts: Sequence[Heading], stars: Stars) -> list[Found]:
    """The heading checks that look at all headings of one visit together."""
    by_index = grouped_by(facts, 1)
    found = [finding("heading", extra, f"a second heading for dstate {index} of visit {visit} "
                    f"(the first is {written(same[0])}); a dstate has one heading")
             for (index,), same in sorted(by_index.items()) for extra in same[1:]]
    found += [finding("heading", Dstate(visit, i, stars.laws[(visit, i)]),
                     f"visit {visit} has headings for some dstates but none for dstate {i}; "
                     "give a heading for every dstate of a visit or for none")
              for i in stars.indices[visit] if (i,) not in by_index]
    first = {i: same[0] for (i,), same in by_index.items()}
    found += _equal_heading_errors(visit, first)
    if not found and all(0 <= h.degrees <= 359 for h in facts):
        found += _clockwise_errors(visit, first, stars)
    return found


def _equal_heading_errors(visit: int, first: dict[int, Heading]) -> list[Found]:
    """Two dstates of one visit never point the same way."""
    seen: dict[int, int] = {}
    found = []
    for index in sorted(first):
        h = first[index]
        if h.degrees in seen:
            found.append(finding("heading", h, f"dstates {seen[h.degrees]} and {index} of visit "
                                f"{visit} have the same heading, {h.degrees}; the dstates "
                                "of a visit point in different directions"))
        seen.setdefault(h.degrees, index)
    return found


def _clockwise_errors(visit: int, first: dict[int, Heading], stars: Stars) -> list[Found]:
    """With K >= 3 numbered dstates, headings must follow the clockwise numbering."""
    if not stars.is_numbered(visit) or len(first) < 3:
        return []
    degrees = [first[i].degrees for i in range(len(first))]
    bad = clockwise_violation(degrees)
    if bad is None:
        return []
    angle = [(degrees[0] - d) % 360 for d in degrees]
    return [finding("heading", first[bad],
                   f"the headings of visit {visit} contradict the clockwise numbering of its "
                   f"dstates: going clockwise from dstate 0 (at {degrees[0]} degrees), dstate "
                   f"{bad - 1} comes {angle[bad - 1]} degrees round but dstate {bad} only "
                   f"{angle[bad]}; headings must decrease from one dstate to the next "
                   "(modulo 360), going round exactly once")]
