"""A second look around a wide place before its star is believed.

Beeson et al. (section 4, "Local Perceptual Models"): the LPM "imposes a
responsibility on the robot: on arrival at a place, it must explore enough
to eliminate uncertainty about which accessible positions are free or
obstructed within the bounded scope of the local place neighborhood". In a
corridor junction the walls are near and the approach scans see them whole;
in a hall (an open room several metres across) the far corners are seen
only at grazing angles from the corridor the robot came in by, and a gap a
few cells wide at a corner reads as a path fragment running into unexplored
space: one visit reads a star with a fragment too many, the next visit of
the same hall reads the true one, no map explains both, and the trace is
split (a development-set run, ``random-office:5:6001``, then grew to 51
places for 23). So at a place whose core is further than
``LOOK_CLEARANCE_M`` from every wall, the robot drives part of the way
towards each of the place's gateways and back, scanning, and reads the star
again from all the scans.
"""
from __future__ import annotations

from bridge.facts.schema import TRAVEL_LAWS
from perception.angles import angle_diff
from perception.detector import is_place, star_from_scans

#: Metres: a place core at least this far from every wall is a hall (a
#: corridor junction's core is within a corridor's width, 1.6-2.4 m in the
#: random offices, of a wall corner: at most about 1.7 m from a wall).
LOOK_CLEARANCE_M = 2.0
#: The share of the way from the place centre to each gateway the robot drives.
LOOK_SHARE = 0.5


def needs_look(star) -> bool:
    """Whether ``star`` (perception.star.Star) is read at a hall's core."""
    return star is not None and star.core_clearance_m >= LOOK_CLEARANCE_M


def look_points(star) -> list[tuple[float, float]]:
    """The points to scan from: ``LOOK_SHARE`` of the way from the place
    centre to every gateway perception found there (those that open no
    fragment too: a door's mouth is a wall the robot should see), in the
    order of their headings (deterministic)."""
    cx, cy = star.center
    gateways = sorted(star.gateways, key=lambda g: (round(g.outward_rad, 6), tuple(g.point)))
    return [(cx + LOOK_SHARE * (float(g.point[0]) - cx), cy + LOOK_SHARE * (float(g.point[1]) - cy))
            for g in gateways]


def arrived_on(star, axis: float, tol: float) -> bool:
    """Whether ``star`` has a dstate the robot, moving along ``axis``, can have
    arrived on (within ``tol`` radians of it, its reverse travelable)."""
    return any(angle_diff(d.heading_rad, axis) < tol
               and star.dstates[d.reverse_index].law in TRAVEL_LAWS for d in star.dstates)


def second_look(agent, star, axis: float, config, tol: float):
    """Drive ``agent`` (a :class:`bridge.agents.robot.SimRobotAgent`) to each
    of :func:`look_points` and back to the centre, scanning, and read the
    star again from all its scans (``config``: the star reading's
    DetectorConfig). The new star when it is a place (or a path ending in
    open space) the robot can have arrived on along ``axis`` (within ``tol``
    radians), else ``star`` as it was."""
    for xy in look_points(star) + [star.center]:
        agent.goto(xy)
        agent.record()
    return _read_again(agent, star, axis, config, tol, open_ok=True)


def _read_again(agent, star, axis: float, config, tol: float, open_ok: bool):
    """The star read again at ``star``'s centre from all of ``agent``'s
    scans when it is a place (or, ``open_ok``, a path ending in open space)
    the robot can have arrived on along ``axis``; else ``star``."""
    again = star_from_scans(agent.buffer, star.center, axis, config)
    if again is not None and (is_place(again, config) or (open_ok and again.ends_in_open_space())) \
            and arrived_on(again, axis, tol):
        return again
    return star


def into_core(agent, star, axis: float, config, tol: float):
    """Drive ``agent`` to the centre of the place whose ``star`` it read, and
    read the star again there from all its scans (:func:`_read_again`): the
    visit is recorded at the place, not where the travel stopped. Called when
    the robot stopped further from the star's centre than a travel that has
    reached a place ever is (``bridge.agents.robot.INTO_CORE_M``). Two
    in-sample sweep runs (``tmaze``, robot seeds 3 and 4): at odometry drift
    0.03 the robot read a dead end's star 2.2 m short of its centre (that
    visit stood at no true place); at range noise 0.05 it read a T 1.5 m
    short of its centre with the far arm as ``none`` (its walls beyond the
    law band from there), and the arm was never driven."""
    agent.goto(star.center)
    agent.record()
    return _read_again(agent, star, axis, config, tol, open_ok=False)
