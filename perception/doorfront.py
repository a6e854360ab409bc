"""The door rule's part in reading a visit (perception.segment, SegmentConfig.crossed
and door_places): the log's route as perception.crossed asks it, the star refinements
that open the doors the route crosses, and where a place only the door rule makes
stands (in the corridor in front of its door, docs/log-truth.md)."""

from __future__ import annotations

import math

from perception.angles import angle_diff
from perception.crossed import CrossedConfig, RouteCrossings, crossed_doors, with_crossed_doors
from perception.segconfig import SegmentConfig
from perception.star import Star

#: door_front: a fragment of the star this close to square with a door is the corridor the
#: door opens off (a door's outward heading is read up to 25 degrees off square; degrees).
FRONT_AXIS_DEG = 45.0


def door_front(plain: Star, route: RouteCrossings | None, config: SegmentConfig) -> tuple[float, float] | None:
    """Where a place that only the door rule makes (``plain``, its star without the doors
    the route crosses, is no place) stands: in the corridor in front of the crossed door
    nearest its core (docs/log-truth.md), the door's foot on the corridor's axis (the line
    through the core along the fragment that runs across the door, within FRONT_AXIS_DEG of
    square to the door's outward heading; else square to it). The medial axis's core that the
    door is credited to can sit up to CrossedConfig.reach_m along the corridor from the
    door (issue 11, session 14: 1.4-2.2 m on the develop logs). None: not such a place."""
    if route is None or plain.is_place():
        return None
    doors = crossed_doors(plain, route, config.crossed or CrossedConfig())
    if not doors:
        return None
    door = min(doors, key=lambda g: (math.dist(g.point, plain.center), g.point))
    axis = door.outward_rad + math.pi / 2
    along = [d.heading_rad for d in plain.dstates if d.outward
             and angle_diff(2 * d.heading_rad, 2 * axis) <= math.radians(2 * FRONT_AXIS_DEG)]
    if along:   # the corridor's own heading, when a fragment runs across the door's
        axis = min(along, key=lambda h: (angle_diff(2 * h, 2 * axis), h))
    ux, uy = math.cos(axis), math.sin(axis)
    cx, cy = plain.center
    t = (door.point[0] - cx) * ux + (door.point[1] - cy) * uy
    return (cx + t * ux, cy + t * uy)


def route_of(records, config: SegmentConfig) -> RouteCrossings | None:
    """The log's route as perception.crossed asks it, when ``config.crossed`` or
    ``config.door_places`` (or ``door_sites``, which implies it) is on."""
    if config.crossed is None and not (config.door_places or config.door_sites):
        return None
    return RouteCrossings([r.pose[:2] for r in records])


def reading_refiner(records, config: SegmentConfig):
    """How a visit's star is refined when read (a joint star too): the doors the route
    crosses, with the door rule (``crossed``) or ``door_places``; None when neither."""
    route = route_of(records, config)
    if route is None:
        return None
    return lambda star: with_crossed_doors(star, route, config.crossed or CrossedConfig())


def door_refiner(records, config: SegmentConfig):
    """The detector's star refinement: the doors the route crosses (None when off)."""
    if config.crossed is None:
        return None
    route = route_of(records, config)
    return lambda star: with_crossed_doors(star, route, config.crossed)
