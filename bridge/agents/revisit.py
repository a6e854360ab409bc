"""Is the finished map to be trusted? A revisit the map may have missed.

The abducer's preferred map is the simplest one the facts allow; when a
misread star (or drift beyond the heading tolerance) forbids folding a
revisit into the place it revisits, the robot's second time round a loop is
a new place, and so the third, and the loop never closes: an in-sample sweep
run (``around-the-block`` robot seed 3, odometry drift 0.05, session 6) read
one corner of the block as a dead end, drove round the block eight times and
ended with 31 places for 4, unique, and said it was done.

The robot has evidence the map does not use: two places of a map cannot
stand where one does. When two visits that the preferred map puts at
different places stood within ``NEAR_M`` of each other in the odometry frame
and read the same star there (the same laws, every dstate's heading within
``ALIGN_RAD`` of its partner's), the odometry and perception together say
they were at one place; the map keeps them apart, so the run says it may
have missed a revisit instead of "done". (Two truly different places with
the same star drifting into one spot by chance need the drift between them
to carry one place's centre onto the other's, within 1.5 m and 30 degrees:
rare while the odometry still means something; when it does not, saying
the map is uncertain is the honest answer anyway.)

Odometry frame, metres and radians; the visits are the explorer's
``VisitRecord`` (``visit``, ``star``, ``center``).
"""
from __future__ import annotations

import math
from typing import Mapping, Sequence

from perception.angles import angle_diff
from perception.coincide import CoincideConfig

#: Metres: two visits' centres this close (odometry) stood in one place
#: neighbourhood (the pairs replay compares, CoincideConfig.near_m: 1.5 m).
NEAR_M = CoincideConfig().near_m
#: Radians: dstate headings this close (A7's head_tol, 30 degrees) point the same way.
ALIGN_RAD = math.radians(30.0)
#: Why the run ends when the map would be complete but keeps such visits apart.
STOP_MISSED_REVISIT = ("the preferred map may have missed a revisit: visits it puts at different "
                       "places stood at one spot (odometry) and read the same star there")


def same_star(a, b, tol: float = ALIGN_RAD) -> bool:
    """Whether stars ``a`` and ``b`` (perception.star.Star, dstates in
    clockwise order) agree under some rotation of the numbering: the same
    number of dstates, each with the same law, headings within ``tol``."""
    n = len(a.dstates)
    if n == 0 or n != len(b.dstates):
        return False
    return any(all(da.law == db.law and angle_diff(da.heading_rad, db.heading_rad) < tol
                   for da, db in zip(a.dstates, b.dstates[k:] + b.dstates[:k]))
               for k in range(n))


def missed_revisits(visits: Sequence, place_of: Mapping[int, int],
                    near_m: float = NEAR_M) -> list[tuple[int, int]]:
    """(u, w), u < w: visits the map puts at different places (``place_of``:
    visit -> place) whose centres lie within ``near_m`` and whose stars are
    :func:`same_star`."""
    out = []
    for j, w in enumerate(visits):
        q = place_of.get(w.visit)
        for u in visits[:j]:
            p = place_of.get(u.visit)
            if (p is not None and q is not None and p != q
                    and math.dist(u.center, w.center) <= near_m and same_star(u.star, w.star)):
                out.append((u.visit, w.visit))
    return out


def missed_revisit_reason(pairs: list[tuple[int, int]]) -> str:
    """The stop reason naming the first few pairs."""
    listed = ", ".join(f"{u} and {w}" for u, w in pairs[:4]) + (" ..." if len(pairs) > 4 else "")
    return f"{STOP_MISSED_REVISIT}: visits {listed}"
