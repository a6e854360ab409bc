"""Fact-file checks of travels and their lengths (SPEC section 1)."""
from __future__ import annotations

from typing import Sequence

from bridge.facts.findings import Found, Stars, finding, grouped_by, written
from bridge.facts.schema import TERMINAL_LAWS, Travel, TravelLength

# --------------------------------------------------------------------------
# travel
# --------------------------------------------------------------------------

def travel_errors(travels: Sequence[Travel], stars: Stars) -> list[Found]:
    """Departure, arrival, and one travel per leaving and per arriving visit."""
    found: list[Found] = []
    for t in travels:
        found += _departure_errors(t, stars)
        found += _arrival_errors(t, stars)
    found += _shared_end_errors(travels, 0, "leaving", "leaves")
    found += _shared_end_errors(travels, 2, "arriving at", "arrives at")
    return found


def _departure_errors(t: Travel, stars: Stars) -> list[Found]:
    """A travel leaves an existing visit along an existing, travelable dstate."""
    if not stars.has(t.visit, t.dstate):
        return [finding("travel", t, "it leaves along a dstate that does not exist: "
                       + stars.no_such_dstate(t.visit, t.dstate))]
    law = stars.laws[(t.visit, t.dstate)]
    if law in TERMINAL_LAWS:
        return [finding("travel", t, f"it leaves visit {t.visit} along dstate {t.dstate}, "
                       f"whose control law is {law}: no travel is possible along it")]
    return []


def _arrival_errors(t: Travel, stars: Stars) -> list[Found]:
    """A travel arrives at an existing later visit, on a dstate it can come in by."""
    if t.to_visit <= t.visit:
        return [finding("travel", t, f"it arrives at visit {t.to_visit}, which is not later "
                       f"than visit {t.visit} it leaves; visits are numbered in the order "
                       "they happen, so a travel always arrives at a later visit")]
    if not stars.has_visit(t.to_visit):
        if t.to_visit == t.visit + 1 and t.visit == stars.last_visit():
            return [finding("travel", t, f"it leaves the last visit, {t.visit}, for the next "
                           f"visit {t.to_visit}, which does not exist")]
        return [finding("travel", t, f"it arrives at visit {t.to_visit}, which does not exist "
                       "(no dstate facts for it)")]
    if not stars.has(t.to_visit, t.arrival):
        return [finding("travel", t, "it arrives on a dstate that does not exist: "
                       + stars.no_such_dstate(t.to_visit, t.arrival))]
    back = stars.only_reverse(t.to_visit, t.arrival)
    law = stars.laws.get((t.to_visit, back)) if back is not None else None
    if law in TERMINAL_LAWS:
        return [finding("travel", t, f"it arrives on dstate {t.arrival} of visit {t.to_visit}, "
                       f"so the robot came in through its reverse, dstate {back}, whose "
                       f"control law is {law}: no travel is possible along it")]
    return []


def _shared_end_errors(travels: Sequence[Travel], field: int, role: str,
                       verb: str) -> list[Found]:
    """At most one travel leaves (field 0) or arrives at (field 2) any visit."""
    found = []
    for (visit,), same in sorted(grouped_by(travels, field).items()):
        for extra in same[1:]:
            found.append(finding("travel", extra,
                                f"a second travel {role} visit {visit} (the first is "
                                f"{written(same[0])}); at most one travel {verb} a visit"))
    return found


# --------------------------------------------------------------------------
# travel_length
# --------------------------------------------------------------------------

def length_errors(lengths: Sequence[TravelLength], travels: Sequence[Travel]) -> list[Found]:
    """Positive, one per visit, and only for a visit that a travel leaves."""
    leaving = {t.visit for t in travels}
    found = [finding("travel_length", x, f"the length must be a positive number of cm, "
                    f"not {x.cm}") for x in lengths if x.cm <= 0]
    found += [finding("travel_length", x, f"no travel leaves visit {x.visit}, so there is "
                     "no travel for this length") for x in lengths if x.visit not in leaving]
    for (visit,), same in sorted(grouped_by(lengths, 0).items()):
        found += [finding("travel_length", extra, f"a second length for the travel leaving "
                         f"visit {visit} (the first is {written(same[0])})")
                  for extra in same[1:]]
    return found


# --------------------------------------------------------------------------
# heading
# --------------------------------------------------------------------------
