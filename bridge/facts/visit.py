"""A visit's facts (SPEC section 1) from a perceived star: one builder for the
simulated explorers (one robot, teams) and log replay."""
from __future__ import annotations

import math
from typing import NamedTuple

from bridge.facts.schema import Dstate, Heading, Observations, Position, Reverse, Travel, TravelLength


def clockwise_degrees(headings_rad: list[float]) -> list[int]:
    """Integer degrees 0..359 of clockwise-ordered headings, kept strictly
    clockwise: two dstates that round to one degree are set 1 degree apart
    (SPEC section 1 wants distinct headings in clockwise order).

    >>> clockwise_degrees([math.radians(a) for a in (90.2, 89.9, 0.0)])
    [90, 89, 0]
    """
    out: list[int] = []
    for h in headings_rad:
        deg = int(round(math.degrees(h))) % 360
        if out and (out[-1] - deg) % 360 == 0:
            deg = (out[-1] - 1) % 360
        out.append(deg)
    return out


def star_facts(visit: int, star) -> Observations:
    """The SPEC section 1 facts of one perceived star (headings to degrees)."""
    obs = Observations()
    degrees = clockwise_degrees([d.heading_rad for d in star.dstates])
    for i, d in enumerate(star.dstates):
        obs.dstates.append(Dstate(visit, i, d.law))
        obs.reverses.append(Reverse(visit, i, d.reverse_index))
        obs.headings.append(Heading(visit, i, degrees[i]))
    return obs


class ArrivingTravel(NamedTuple):
    """The travel that arrived at a visit: from which visit, along which of its
    dstates, onto which dstate of the new visit, and its odometric length (m)."""

    from_visit: int
    dstate: int
    arrival_dstate: int
    length_m: float


def length_cm(length_m: float) -> int:
    """A travel length as the integer centimetres of ``travel_length/2`` (at least 1)."""
    return max(1, int(round(length_m * 100)))


def position_fact(visit: int, xy_m: tuple[float, float]) -> Position:
    """Visit ``visit``'s ``position`` fact (extension P): a point in its trace's
    odometry frame, metres, as integer centimetres."""
    return Position(visit, round(xy_m[0] * 100), round(xy_m[1] * 100))


def visit_facts(visit: int, star, arriving: ArrivingTravel | None) -> Observations:
    """The facts of a visit: its star, and the travel that arrived at it."""
    facts = star_facts(visit, star)
    if arriving is not None:
        facts.travels.append(Travel(arriving.from_visit, arriving.dstate, visit, arriving.arrival_dstate))
        facts.lengths.append(TravelLength(arriving.from_visit, length_cm(arriving.length_m)))
    return facts
