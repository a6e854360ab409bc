"""The one rule that names the control law of a path fragment.

Both the robot (from its own scan, :func:`sim.control.scan_law`) and the
built-in worlds' ground truth (from the geometry, :func:`geometric_law`) name
a fragment's law with :func:`law_rule`, over the same window along the
fragment's axis:

- the fragment is *blocked* (``deadend``) when a robot-wide sweep from the
  place along it meets a wall within ``BLOCK_RANGE``;
- otherwise look along the axis from ``WINDOW[0]`` to ``WINDOW[1]`` metres
  past the start of wall support (the first axis point, within
  ``SUPPORT_SEARCH`` m, with a wall within ``LAW_WALL_M`` of the axis on
  either side; so a fragment leaving a round atrium is judged on the hallway
  it enters): a side *has a wall* when at least half the samples there see a
  wall within ``LAW_WALL_M`` = 1.5 m of the axis on that side (both numbers of
  the band come from :mod:`perception.lawband`, shared with perception's star);
- ``midline`` with walls on both sides, ``leftwall`` / ``rightwall`` with a
  wall on that side only, ``none`` with walls on neither side (open space);
- a band against borderline widths: a wall-following law also needs the
  other side clearly open (no wall within ``LAW_OPEN_M`` = 2.0 m on at
  least half the samples); a corridor with one wall within 1.5 m and the
  other within 2.0 m is ``midline``. (Without it a 3 m corridor, walls at
  1.5 m give or take the sensor's noise, read midline at one visit and
  leftwall at the next, and the two visits could not be one place.)

Names follow the facts of SPEC section 1 (and Beeson et al. 2005, section 4.3,
paper 000: Midline, LeftWall, RightWall, DeadEnd, None).
"""
from __future__ import annotations

import math

import numpy as np

from perception.lawband import LAW_OPEN_M, LAW_WALL_M

from .geometry import cast_rays

#: A fragment is blocked when a robot-wide sweep along it meets a wall this close.
BLOCK_RANGE = 1.5
#: Axis window (metres past the start of wall support) over which the sides are judged.
WINDOW = (0.0, 3.0)
#: How far along the axis the start of wall support is looked for (then: open space).
SUPPORT_SEARCH = 6.0
#: Nearest axis distance considered (the place's own neighbourhood is skipped).
AXIS_START = 1.0
#: Axis sampling step.
AXIS_STEP = 0.25
#: Half-width of the sweep that decides whether a fragment is blocked.
SWEEP_HALF_WIDTH = 0.25

TRAVEL_LAWS = ("midline", "leftwall", "rightwall")
TERMINAL_LAWS = ("deadend", "none")
LAWS = TRAVEL_LAWS + TERMINAL_LAWS


def law_rule(left_wall: bool, right_wall: bool, blocked: bool,
             left_near: bool | None = None, right_near: bool | None = None) -> str:
    """The control law of a fragment from its wall support (see the module text).

    ``left_wall`` / ``right_wall``: a wall within LAW_WALL_M on that side;
    ``left_near`` / ``right_near``: a wall within LAW_OPEN_M (default: the
    same as within LAW_WALL_M, the rule without the band).

    >>> law_rule(True, False, False), law_rule(True, False, False, True, True)
    ('leftwall', 'midline')
    """
    if blocked:
        return "deadend"
    left_near = left_wall if left_near is None else (left_near or left_wall)
    right_near = right_wall if right_near is None else (right_near or right_wall)
    if (left_wall or right_wall) and left_near and right_near:
        return "midline"
    if left_wall:
        return "leftwall"
    if right_wall:
        return "rightwall"
    return "none"


def law_from_support(free_ahead: float, axis: np.ndarray, left: np.ndarray, right: np.ndarray) -> str:
    """:func:`law_rule` over sampled support.

    ``free_ahead``: free distance of the robot-wide sweep along the fragment;
    ``axis``: increasing axis distances of the samples; ``left`` / ``right``:
    lateral distance to the nearest wall on each side at each sample (inf: none).
    Samples beyond the free distance are ignored.
    """
    if free_ahead < BLOCK_RANGE:
        return "deadend"
    axis, left, right = map(np.asarray, (axis, left, right))
    ok = (axis >= AXIS_START) & (axis <= free_ahead - SWEEP_HALF_WIDTH)
    axis, lw, rw = axis[ok], left[ok] <= LAW_WALL_M, right[ok] <= LAW_WALL_M
    support = np.flatnonzero((lw | rw) & (axis <= AXIS_START + SUPPORT_SEARCH))
    if len(support) == 0:
        return law_rule(False, False, False)
    s0 = axis[support[0]]
    win = (axis >= s0 + WINDOW[0]) & (axis <= s0 + WINDOW[1])
    return law_rule(bool(lw[win].mean() >= 0.5), bool(rw[win].mean() >= 0.5), False,
                    bool((left[ok][win] <= LAW_OPEN_M).mean() >= 0.5),
                    bool((right[ok][win] <= LAW_OPEN_M).mean() >= 0.5))


def axis_samples() -> np.ndarray:
    """Axis distances at which wall support is sampled."""
    top = AXIS_START + SUPPORT_SEARCH + WINDOW[1]
    return np.arange(AXIS_START, top + 1e-9, AXIS_STEP)


def geometric_law(segments: np.ndarray, x: float, y: float, heading: float,
                  sweep: float = SWEEP_HALF_WIDTH) -> str:
    """The law of the fragment leaving (x, y) along ``heading``, from the walls
    themselves: what the ground truth of the built-in worlds stores."""
    c, s = math.cos(heading), math.sin(heading)
    nx, ny = -s, c                                     # left normal
    offsets = (-sweep, 0.0, sweep)
    free = min(float(cast_rays((x + o * nx, y + o * ny), np.array([heading]), segments)[0])
               for o in offsets)
    axis = axis_samples()
    pts_x, pts_y = x + axis * c, y + axis * s
    left = np.array([cast_rays((px, py), np.array([heading + math.pi / 2]), segments)[0]
                     for px, py in zip(pts_x, pts_y)])
    right = np.array([cast_rays((px, py), np.array([heading - math.pi / 2]), segments)[0]
                      for px, py in zip(pts_x, pts_y)])
    return law_from_support(free, axis, left, right)
