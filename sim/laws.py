"""The rule that names the control law of a path fragment, and its two bands.

One rule (:func:`law_rule` over :func:`law_from_support`), applied with two
*bands* (:class:`LawBand`) that are chosen for different reasons:

- the **ground truth** (:func:`geometric_law` with :data:`BUILDING_BAND`)
  names a fragment by what the building is there, fixed by geometry alone:
  a *corridor* is a passage at most ``CORRIDOR_MAX_WIDTH_M`` = 5 m wide
  (walls within 2.5 m of its axis), an *open space* (a hall) is wider
  (``HALL_MIN_WIDTH_M`` = 6 m: walls 3 m or more from a line through it),
  and a fragment ends at a wall (``deadend``) when a robot-wide sweep along
  it meets a wall within the corridor half-width (the end wall of a
  corridor stands half its width beyond its last place). It does not change
  with what the robot senses or how far its control laws reach;
- the **robot** (:func:`sim.scanview.scan_law`, on the walls of its own
  scan, and perception's star) uses the band of its control laws
  (:mod:`perception.lawband`): how far beside the axis its midline and
  wall-following laws look for walls. The simulated robot's laws reach
  the building band (its laser sees 10 m; :data:`ROBOT_BAND`), so what it
  can travel and what the truth calls a corridor agree; a robot whose laws
  reached less would find fragments the truth calls corridors untravelable,
  and the truth would say so rather than follow it.

The true *topology* (places, segments, paths: :func:`sim.truth.truth_from_graph`)
comes from the world's place graph and never from a band; the band only
names the laws.

The rule, for a band ``(wall_m, open_m, block_m)``:

- the fragment is *blocked* (``deadend``) when a robot-wide sweep from the
  place along it meets a wall within ``block_m``;
- otherwise look along the axis from ``WINDOW[0]`` to ``WINDOW[1]`` metres
  past the start of wall support (the first axis point, within
  ``SUPPORT_SEARCH`` m, with a wall within ``wall_m`` of the axis on both
  sides, or failing one, on either side; so a fragment leaving a round atrium
  is judged on the hallway it enters, and one leaving a sharp junction of
  wide corridors on its own corridor, not beside the other's mouth): a side
  *has a wall* when at least half the samples there see a wall within
  ``wall_m`` of the axis on that side;
- ``midline`` with walls on both sides, ``leftwall`` / ``rightwall`` with a
  wall on that side only, ``none`` with walls on neither side (open space);
- a band against borderline widths: a wall-following law also needs the
  other side clearly open (no wall within ``open_m`` on at least half the
  samples); a corridor with one wall within ``wall_m`` and the other within
  ``open_m`` is ``midline``. (Without it a corridor whose walls sit at the
  band's edge, give or take the sensor's noise, read midline at one visit
  and leftwall at the next, and the two visits could not be one place.)

The inward dstate of a fragment that *ends* at a place (:func:`inward_law`)
is never travelable: ``deadend`` when the way on meets a wall across
corridor-wide space (every point on the way within ``wall_m`` of a wall: the
far wall of the corridor the fragment ends in, at any angle), ``none`` when
the way on crosses open space (a hall, an atrium).

Names follow the facts of SPEC section 1 (and Beeson et al. 2005, section 4.3,
paper 000: Midline, LeftWall, RightWall, DeadEnd, None).
"""
from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from perception.lawband import WIDE_LAW_BLOCK_M, WIDE_LAW_OPEN_M, WIDE_LAW_WALL_M

from .geometry import cast_rays, point_segment_distance


class LawBand(NamedTuple):
    """How far from a fragment's axis walls count (metres): ``wall_m`` a wall
    this close supports a law on its side; ``open_m`` the other side is open
    (for a wall-following law) only with no wall this close; ``block_m`` a
    wall this close straight ahead blocks the fragment (``deadend``)."""

    wall_m: float
    open_m: float
    block_m: float


#: Widest passage (m) the ground truth calls a corridor (walls on both sides).
CORRIDOR_MAX_WIDTH_M = 5.0
#: Narrowest open space (m) the ground truth calls a hall: no corridor walls across it.
HALL_MIN_WIDTH_M = 6.0
#: The ground truth's band: the building's geometry (see the module text).
BUILDING_BAND = LawBand(CORRIDOR_MAX_WIDTH_M / 2, HALL_MIN_WIDTH_M / 2, CORRIDOR_MAX_WIDTH_M / 2)
#: The simulated robot's band: its control laws' reach (:mod:`perception.lawband`).
ROBOT_BAND = LawBand(WIDE_LAW_WALL_M, WIDE_LAW_OPEN_M, WIDE_LAW_BLOCK_M)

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

    ``left_wall`` / ``right_wall``: a wall within the band's ``wall_m`` on that
    side; ``left_near`` / ``right_near``: a wall within its ``open_m`` (default:
    the same as within ``wall_m``, the rule without the open band).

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


def law_from_support(free_ahead: float, axis: np.ndarray, left: np.ndarray, right: np.ndarray,
                     band: LawBand = BUILDING_BAND) -> str:
    """:func:`law_rule` over sampled support, with ``band``.

    ``free_ahead``: free distance of the robot-wide sweep along the fragment;
    ``axis``: increasing axis distances of the samples; ``left`` / ``right``:
    lateral distance to the nearest wall on each side at each sample (inf: none).
    Samples beyond the free distance are ignored.
    """
    if free_ahead < band.block_m:
        return "deadend"
    axis, left, right = map(np.asarray, (axis, left, right))
    ok = (axis >= AXIS_START) & (axis <= free_ahead - SWEEP_HALF_WIDTH)
    axis, lw, rw = axis[ok], left[ok] <= band.wall_m, right[ok] <= band.wall_m
    near = axis <= AXIS_START + SUPPORT_SEARCH
    both, either = np.flatnonzero(lw & rw & near), np.flatnonzero((lw | rw) & near)
    if len(either) == 0:
        return law_rule(False, False, False)
    s0 = axis[both[0] if len(both) else either[0]]
    win = (axis >= s0 + WINDOW[0]) & (axis <= s0 + WINDOW[1])
    return law_rule(bool(lw[win].mean() >= 0.5), bool(rw[win].mean() >= 0.5), False,
                    bool((left[ok][win] <= band.open_m).mean() >= 0.5),
                    bool((right[ok][win] <= band.open_m).mean() >= 0.5))


def axis_samples() -> np.ndarray:
    """Axis distances at which wall support is sampled."""
    top = AXIS_START + SUPPORT_SEARCH + WINDOW[1]
    return np.arange(AXIS_START, top + 1e-9, AXIS_STEP)


def geometric_law(segments: np.ndarray, x: float, y: float, heading: float,
                  sweep: float = SWEEP_HALF_WIDTH, band: LawBand = BUILDING_BAND) -> str:
    """The law of the fragment leaving (x, y) along ``heading``, from the walls
    ``segments`` themselves, by ``band`` (default the building's: what the
    ground truth of the built-in worlds stores)."""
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
    return law_from_support(free, axis, left, right, band)


def inward_law(segments: np.ndarray, x: float, y: float, heading: float, band: LawBand = BUILDING_BAND,
               step: float = AXIS_STEP) -> str:
    """The law of the inward dstate of a fragment ending at (x, y), facing
    ``heading`` (see the module text): ``deadend`` when the way on is blocked
    within ``band.block_m``, or meets a wall with every point before it within
    ``band.wall_m`` of some wall (corridor-wide space); else ``none``. (As
    perception projects an inward gateway: Beeson et al. 2005, footnote 4.)"""
    free = float(cast_rays((x, y), np.array([heading]), segments)[0])
    if free < band.block_m:
        return "deadend"
    if not math.isfinite(free):
        return "none"
    t = np.arange(0.0, free, step)
    pts = np.stack([x + t * math.cos(heading), y + t * math.sin(heading)], axis=1)
    return "deadend" if bool((point_segment_distance(pts, segments) <= band.wall_m).all()) else "none"
