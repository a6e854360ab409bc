"""Open space a star does not account for: directions from a place's centre
along which the robot's own scans saw free space wider than a corridor.

Why: a wide junction (corridors 3-4 m) can read as a dead end when the
projection of its one fragment's gateway runs into the open and no other
gateway opens a fragment; the map then has nothing left to explore and the
run says it is done with a wrong map (develop ``wild-office:3:3002``: the
junction of three 3-4 m corridors read ``none leftwall`` on both visits, its
LPM open 5 m and more to the east, west and north). A true dead end's LPM
has walls within about half the corridor's width of its centre in every
direction but the corridor's own: a ray from the centre along which the
seen free space stays wider than :data:`OPEN_HALF_WIDTH_M` either side for
:data:`OPEN_REACH_M` leaves through space the star does not describe.

Only cells the scans saw free count (unknown space is no evidence of room),
and the width is measured to the nearest cell not seen free. Headings are
radians, counter-clockwise, odometry frame; distances in metres.
"""
from __future__ import annotations

import math
from typing import NamedTuple, Sequence

import numpy as np
from scipy import ndimage

from perception.angles import angle_diff
from perception.grid_rays import GridFrame, first_outside

#: Metres of seen free space either side of the ray, all along it: wider than any
#: comfort-band corridor (2.4 m: 1.2 m, less a cell of wall dilation), narrower than a
#: 3 m wild corridor's 1.5 m.
OPEN_HALF_WIDTH_M = 1.35
#: Metres the ray must run that wide from the centre: beyond the place's own room. A
#: hall entered by one corridor is a true dead end whose own space is wide: in a 7 m hall
#: (the random offices') the region 1.35 m inside its walls reaches 3.0 m from the centre
#: along a diagonal, in an 8 m hall (the wild offices' largest) 3.75 m (develop
#: ``random-office:5:3002`` with 3.0 m here: its true map called "may be wrong" by two
#: hall visits, at 46 and 136 degrees). The wide junction of develop ``wild-office:3:3002``
#: is open 6 m and more.
OPEN_REACH_M = 5.0
#: Radians: a direction within this of an outward dstate's heading is that dstate's.
COVER_RAD = math.radians(45.0)
#: Radians between the rays cast.
STEP_RAD = math.radians(2.0)


class OpenDirection(NamedTuple):
    """A ray from the centre through seen free space wider than a corridor."""

    heading_rad: float
    reach_m: float        # how far it stays that wide (capped by the LPM's edge)


def open_reach(wide: np.ndarray, frame: GridFrame, center, heading: float, max_m: float) -> float:
    """Metres from ``center`` along ``heading`` over which every cell is in ``wide``
    (a boolean grid), sampled every half cell, up to ``max_m``."""
    step = 0.5 * frame.resolution
    s = np.arange(int(max_m / step) + 1) * step
    k = first_outside(wide, frame.to_cell(center), heading, s / frame.resolution)
    return max_m if k == len(s) else float(s[k])


def uncovered_open(free: np.ndarray, frame: GridFrame, center, covered: Sequence[float],
                   half_width_m: float = OPEN_HALF_WIDTH_M, reach_m: float = OPEN_REACH_M,
                   cover_rad: float = COVER_RAD) -> list[OpenDirection]:
    """The directions from ``center`` farther than ``cover_rad`` from every heading in
    ``covered`` (a star's outward dstates) along which the cells seen free (``free``)
    stay at least ``half_width_m`` from every cell not seen free for ``reach_m``."""
    wide = ndimage.distance_transform_edt(free) * frame.resolution >= half_width_m
    out = []
    for k in range(int(round(2 * math.pi / STEP_RAD))):
        heading = k * STEP_RAD - math.pi
        if any(angle_diff(heading, h) <= cover_rad for h in covered):
            continue
        reach = open_reach(wide, frame, center, heading, reach_m)
        if reach >= reach_m:
            out.append(OpenDirection(heading, reach))
    return out


def is_dead_end(star) -> bool:
    """Whether ``star`` (perception.star.Star) is one fragment ending here: one outward
    dstate and its inward one (``deadend``, or ``none`` for a path ending in the open)."""
    return len(star.dstates) == 2 and sum(d.outward for d in star.dstates) == 1
