"""Is the finished map to be trusted? An opening read as a door that may be a corridor.

A gateway opens a path fragment only when its opening is at least 1.1 m wide
(``GatewayConfig.min_gateway_halfwidth_m``, 0.55 m half-width): narrower, it
is taken for a door or an alcove. A corridor 1.1-1.2 m wide measures 0.50 m
there, so its arm opens no fragment; when that arm was the only way on, the
place reads as a dead end, nothing is left to travel, and the run said it was
done with a wrong map (a hand-drawn L whose second leg is 1.15 m wide,
``tests/test_narrow_openings.py``: 2 places for 3, unique, "done"). The wide
settings' ``narrow`` rule (``GatewayConfig.min_walled_gateway_halfwidth_m``,
:data:`bridge.agents.seeing.WALLED_GATEWAY_HALFWIDTH_M`, 0.45 m) opens such a
gateway when the corridor beyond it is seen walled for 3 m, but it stays off:
1 m before a 1.1 m door the unseen room looks walled too and the star gains a
false fragment (session 10). What is too costly to believe at every visit is
cheap to ask of a finished map: when the visit's own scans, read again with the
``narrow`` rule, open more fragments than read with the robot's rules, the run
says the map may be wrong instead of "done" (``CHECK_NARROW_OPENINGS``, on).
The map itself is not changed.

Comfort-band offices: their doors (0.9 m) measure about 0.40 m and their
alcoves (1.0 m, 0.6 m deep) are not walled for 3 m, so neither opens a
fragment under the ``narrow`` rule.
"""
from __future__ import annotations

import math
from typing import Sequence

from bridge.agents.deadends import naming_visits
from bridge.agents.seeing import WALLED_GATEWAY_HALFWIDTH_M, star_config
from perception.angles import angle_diff
from perception.detector import star_from_scans

#: Check the openings of a finished map's visits (see the module docstring).
CHECK_NARROW_OPENINGS = True
#: Radians: an outward dstate of the ``narrow`` reading this far from every one of the usual
#: reading's is the fragment only the ``narrow`` rule opens (the one the reason names).
NEW_HEADING_RAD = 0.5
#: Why the run ends when the map would be complete but an opening may be a corridor.
STOP_NARROW_OPENING = ("the preferred map may be wrong: an opening read as a door is walled for 3 m "
                       "beyond, as a corridor 1.1-1.2 m wide would be")


def _outward(star) -> list[float]:
    """Headings (radians) of ``star``'s outward dstates (none for no star)."""
    return [] if star is None else [d.heading_rad for d in star.dstates if d.outward]


def _maybe_narrow(star) -> bool:
    """Whether ``star`` has a gateway that opens no fragment and is at least as wide as the
    ``narrow`` rule's minimum (the only gateways that rule can change)."""
    return any(not g.opens_fragment and g.clearance_m >= WALLED_GATEWAY_HALFWIDTH_M for g in star.gateways)


def narrow_openings(visits: Sequence) -> list[tuple[int, float]]:
    """(visit, heading in degrees) of each visit (the explorer's ``VisitRecord``:
    ``visit``, ``star``, ``scans``, ``arrival_heading``) whose own scans, read again at
    its star's centre, open more fragments with the ``narrow`` rule than without it
    (the heading: the first outward dstate only the ``narrow`` reading has)."""
    config = star_config()
    narrow = config._replace(gateway=config.gateway._replace(
        min_walled_gateway_halfwidth_m=WALLED_GATEWAY_HALFWIDTH_M))
    out = []
    for rec in visits:
        star, scans = rec.star, getattr(rec, "scans", None)
        if not scans or star is None or not _maybe_narrow(star):
            continue            # a record without its scans (a test's) has nothing to read
        arrival = getattr(rec, "arrival_heading", None)
        usual = _outward(star_from_scans(scans, star.center, arrival, config))
        wider = _outward(star_from_scans(scans, star.center, arrival, narrow))
        if len(wider) > len(usual):
            new = [h for h in wider if all(angle_diff(h, u) > NEW_HEADING_RAD for u in usual)]
            out.append((rec.visit, math.degrees((new or wider)[0])))
    return out


def narrow_opening_reason(found: list[tuple[int, float]]) -> str:
    """The stop reason naming the first few such visits."""
    return naming_visits(STOP_NARROW_OPENING, found)
