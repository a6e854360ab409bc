"""A star that does not hold the way the robot came in (issue 13, session 12).

A travel arrives along a corridor; the corridor it came by is a travelable
dstate of the place it arrives at, pointing back along the arrival heading
(the corridor axis on arrival, :meth:`bridge.agents.robot.SimRobotAgent.leave`).
When perception reads the place's star without that fragment (on develop
``wild-office:3:13001:3`` a four-way place was read as the two dstates across
it, 80 degrees from the way in), :func:`bridge.agents.robot.arrival_dstate`
still takes the nearest dstate, so the map takes the other corridor for the
way back: a corridor never driven counts as explored and the map looks
finished while a place beyond it was never seen. Such a map may be complete
only by accident, so the explorer does not call it done
(:func:`way_in_reason`, asked by :func:`bridge.agents.explore.stop_reason`).
"""
from __future__ import annotations

import math
from typing import Sequence

from bridge.facts.schema import TRAVEL_LAWS
from perception.angles import angle_diff

#: Whether a map that would be done is refused when a visit's star holds no
#: travelable dstate near the way the robot came in.
WAY_IN_CHECK = True

#: Degrees: the most the nearest travelable dstate of a visit may lie from the
#: reverse of its arrival heading and still be the way in (half a right
#: angle: at a right-angled place any farther dstate is another corridor; the
#: develop worlds' ways in lie within a few degrees, the missing one 80 off).
WAY_IN_MAX_DEG = 45.0


def way_in_gap(star, arrival_heading: float | None) -> float | None:
    """Degrees from the reverse of ``arrival_heading`` (radians, odometry
    frame) to the nearest travelable dstate of ``star`` (180 when it has
    none); None for a visit nobody travelled to (the start)."""
    if arrival_heading is None:
        return None
    back = arrival_heading + math.pi
    gaps = [angle_diff(d.heading_rad, back) for d in star.dstates if d.law in TRAVEL_LAWS]
    return math.degrees(min(gaps, default=math.pi))


def missing_ways_in(visits: Sequence) -> list[tuple[int, float]]:
    """(visit, degrees) of the visits (:class:`bridge.agents.explore.VisitRecord`)
    whose star holds no travelable dstate within :data:`WAY_IN_MAX_DEG` of
    the way they came in."""
    out = []
    for rec in visits:
        gap = way_in_gap(rec.star, getattr(rec, "arrival_heading", None))
        if gap is not None and gap > WAY_IN_MAX_DEG:
            out.append((rec.visit, gap))
    return out


def way_in_reason(visits: Sequence) -> str | None:
    """Why a map that would be done may be unfinished (with
    :data:`WAY_IN_CHECK`), or None."""
    missing = missing_ways_in(visits) if WAY_IN_CHECK else []
    if not missing:
        return None
    named = ", ".join(f"visit {v} ({gap:.0f} deg off)" for v, gap in missing)
    return (f"the preferred map may be unfinished: the star read at {named} holds no travelable dstate "
            f"along the way the robot came in (a fragment unseen there: a corridor the map takes for "
            f"the way back may never have been driven)")
