"""Is the finished map to be trusted? A dead end that sees open space.

A wide junction (corridors 3-4 m) can read as a dead end on every visit: the
projection of its one fragment's gateway runs into the open, no other gateway
opens a fragment, and the preferred map, with nothing left to explore, is
complete and unique (develop ``wild-office:3:3002``: 3 places for 8, said
done; the junction read ``none leftwall`` twice with open space 5 m and more
to the east, west and north in its LPM). The robot has the evidence: each
visit's scans. When a visit's star is a dead end (:func:`perception.openspace.is_dead_end`)
and its LPM, read again at the star's centre from the visit's own scans, has
seen free space wider than a corridor running from the centre in a direction
no outward dstate covers (:func:`perception.openspace.uncovered_open`), the
run says the map may be wrong instead of "done" (``CHECK_DEAD_ENDS``, on).

Comfort-band offices: a dead end of a corridor up to 2.4 m has walls within
1.2 m of its centre everywhere but along its corridor, and a door or alcove
opposite it is under 1.4 m wide, so no ray qualifies there.
"""
from __future__ import annotations

import math
from typing import Sequence

from bridge.agents.seeing import star_config
from perception.grid_rays import GridFrame
from perception.lpm import build_lpm
from perception.openspace import is_dead_end, uncovered_open
from perception.skeleton import free_space

#: Check the dead ends of a finished map (see the module docstring).
CHECK_DEAD_ENDS = True
#: Why the run ends when the map would be complete but a dead end sees open space.
STOP_OPEN_DEAD_END = ("the preferred map may be wrong: a dead end's own scans saw open space "
                      "wider than a corridor where no dstate leaves")


def open_dead_ends(visits: Sequence) -> list[tuple[int, float]]:
    """(visit, heading in degrees) of each visit (the explorer's ``VisitRecord``:
    ``visit``, ``star``, ``scans``) whose star is a dead end and whose own scans
    saw open space no outward dstate covers (the middle such heading)."""
    config = star_config()
    out = []
    for rec in visits:
        star, scans = rec.star, getattr(rec, "scans", None)
        if not scans or star is None or not is_dead_end(star):
            continue            # a record without its scans (a test's) has nothing to read
        lpm = build_lpm(rec.scans, star.center, config.lpm)
        free, _, _, _ = free_space(lpm.occupancy(), lpm.resolution, config.skeleton)
        covered = [d.heading_rad for d in star.dstates if d.outward]
        found = uncovered_open(free, GridFrame(lpm.origin, lpm.resolution), star.center, covered)
        if found:
            out.append((rec.visit, math.degrees(found[len(found) // 2].heading_rad)))
    return out


def naming_visits(stop: str, found: list[tuple[int, float]]) -> str:
    """``stop`` followed by the first few of ``found``'s (visit, heading in degrees)."""
    listed = ", ".join(f"{v} (heading {h:.0f} deg)" for v, h in found[:4]) + (" ..." if len(found) > 4 else "")
    return f"{stop}: visits {listed}"


def open_dead_end_reason(found: list[tuple[int, float]]) -> str:
    """The stop reason naming the first few such visits."""
    return naming_visits(STOP_OPEN_DEAD_END, found)
