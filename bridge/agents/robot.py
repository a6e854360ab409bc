"""The simulated robot as the explorers drive it: control laws from ``sim``,
place detection and stars from ``perception``, in the robot's odometry frame."""
from __future__ import annotations

import math
from typing import Sequence

import numpy as np

from bridge.agents import seeing
from bridge.agents.earlyentry import EarlyEntry
from bridge.agents.lookaround import arrived_on, into_core, needs_look
from bridge.agents.lookmatch import look
from bridge.agents.seeing import detector_config, star_config
from bridge.facts.schema import TRAVEL_LAWS
from bridge.facts.visit import ArrivingTravel
from perception.angles import angle_diff, wrap_angle
from perception.detector import PlaceDetector, is_place, place_centre, star_from_scans, stars_near
from perception.lpm import Pose, make_scan
from sim.control import travel, turn_to
from sim.noise import SimNoise
from sim.robot import Robot
from sim.scanview import free_ahead

#: Metres of approach (odometric path) whose scans go into a place's LPM.
APPROACH_M = 4.0
#: A place reached by travel lies on the path travelled: a place centre further
#: than this (metres) to the side of the corridor axis is a side opening (an
#: alcove, a door), not the next place. (1.0 m missed the ACES atrium, whose
#: centre perception put 1.1 m off the axis of a robot crossing it.)
OFF_AXIS_M = 1.5
#: Metres: a place centre the scans show this far from the detector's core
#: is driven to before the star is read (see SimRobotAgent._recentre).
RECENTRE_M = 0.5
#: Metres: a travel passing this close to the arrival centre (beyond the
#: closest it gets) has reached it, for its length (see centre_to_centre).
CENTRE_PASS_M = 1.0
#: Metres: a robot stopped further than this from its star's centre has not
#: reached the place (CENTRE_PASS_M's rule): it goes there (lookaround.into_core).
INTO_CORE_M = CENTRE_PASS_M
#: A travel blocked within this many metres of its start did not start well.
START_BLOCKED_M = 1.0
#: A wall this close straight ahead (metres, robot's own scan) ends a travel.
WALL_AHEAD_M = 1.0
#: A dead end read while the way ahead is open further than this (metres) is
#: not the end yet.
DEAD_END_OPEN_M = 2.0
#: Metres: a robot stopped by a wall looks this far around it for the place it
#: is in (the centre of a 7-8 m hall is 3-4 m from where its far wall stops it).
WALL_PLACE_M = 5.0
#: Metres back along the way of a second LPM for that look: the mouth of a 7 m
#: hall's corridor lies at the edge of an LPM centred at its far wall, too short
#: a stretch of corridor for the skeleton to keep (no gateway, no star).
WALL_BACK_M = 3.0
#: Radians: a star's dstate within this of the travel's axis can be the one arrived on.
ARRIVAL_TOL = math.radians(60.0)
#: A false stop's excursion is left out of the arrival heading (_motion_heading).
EXCURSION_ASIDE = False  # off since session 15 (not the culprit, session 16: never scored held out alone)
class ExploreError(RuntimeError):
    """The robot could not go on (perception found no place, a travel failed)."""


class NoPlaceAtWall(ExploreError):
    """A travel ended at a wall and no rule finds the place it ended in: the
    run cannot go on from here (its map is unfinished)."""


class BlockedAtStart(ExploreError):
    """A travel was blocked within START_BLOCKED_M of where it began (the
    robot started it facing a wall corner, not the corridor)."""


def _off_axis(point: tuple[float, float], origin: tuple[float, float], axis: float) -> float:
    """Distance (m) of ``point`` from the line through ``origin`` along ``axis``."""
    dx, dy = point[0] - origin[0], point[1] - origin[1]
    return abs(-math.sin(axis) * dx + math.cos(axis) * dy)


def arrival_dstate(star, heading: float) -> int:
    """The dstate the robot arrived on: facing along the travel direction, and
    whose reverse (the way it came in) is travelable."""
    ok = [i for i, d in enumerate(star.dstates)
          if star.dstates[d.reverse_index].law in TRAVEL_LAWS]
    if not ok:
        raise ExploreError("the perceived star has no dstate the robot can have arrived on")
    return min(ok, key=lambda i: (angle_diff(star.dstates[i].heading_rad, heading), i))


def arriving_travel(star, left: tuple[int, int, float] | None,
                    heading: float | None) -> ArrivingTravel | None:
    """The travel that ended at ``star``: left from (visit, dstate, length m)
    ``left``, arrived on the dstate :func:`arrival_dstate` picks for the
    arrival ``heading``; None for a start visit (``left`` None)."""
    if left is None:
        return None
    return ArrivingTravel(left[0], left[1], arrival_dstate(star, heading), left[2])  # type: ignore[arg-type]


def centre_to_centre(path: Sequence, centre: tuple[float, float]) -> float:
    """Metres along ``path`` (poses with x, y, from the departure place's
    centre) up to the first point that comes within ``CENTRE_PASS_M`` of the
    closest the path gets to the arrival place's ``centre``, plus the
    straight rest: the travel's length as a property of the segment. The
    robot may have run past the centre (to a hall's far wall) and come back,
    or stopped short of it before driving there; neither counts twice.

    >>> from collections import namedtuple
    >>> P = namedtuple("P", "x y")
    >>> path = [P(0, 0), P(5, 0), P(10, 0), P(12, 0), P(10, 0.1)]   # past the centre and back
    >>> round(centre_to_centre(path, (10.0, 0.1)), 2)
    10.1
    """
    if not path:
        return 0.0
    xy = np.array([(p.x, p.y) for p in path], dtype=float)
    arc = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    gap = np.hypot(xy[:, 0] - centre[0], xy[:, 1] - centre[1])
    k = int(np.flatnonzero(gap <= gap.min() + CENTRE_PASS_M)[0])
    return float(arc[k] + gap[k])


def without_detours(path: Sequence, start: int, detours: Sequence[tuple[int, int]]) -> list:
    """``path[start:]`` without the excursions of false stops: a span ``(a, b)``
    of ``detours`` left the way at index ``a`` for a stop that was no place (a
    door, an alcove) and was back on it at ``b``. An excursion is no part of the
    segment; its metres made two travels of one segment disagree in length.

    >>> without_detours(list("abcdefg"), 1, [(2, 4), (0, 1)])
    ['b', 'c', 'f', 'g']
    """
    drop = {i for a, b in detours if a >= start for i in range(a + 1, b + 1)}
    return [p for i, p in enumerate(path) if i >= start and i not in drop]


class SimRobotAgent:
    """The robot side: drive by control laws, perceive places with perception."""

    def __init__(self, world, seed: int, noise: SimNoise | None = None):
        self.robot = Robot(world, seed=seed, **(noise or SimNoise()).robot_kwargs())
        self.buffer: list[tuple[object, object]] = []   # (perception Scan, Pose) of the approach
        self.core: tuple[float, float] | None = None    # place centre perception last reported
        self.star = None                                 # the star read on arrival
        self.walled = False                              # the last stop was a wall ahead
        self.detours: list[tuple[int, int]] = []         # odometry-trajectory spans of false stops
        self.rejected: list[tuple[float, float]] = []    # this travel's false stops' cores
        self.leg = EarlyEntry(False)                     # the stop test's memory over one leg

    def record(self) -> None:
        s, o = self.robot.scan, self.robot.odom
        self.buffer.append((make_scan(s.ranges, s.angles, s.max_range), Pose(o.x, o.y, o.theta)))

    def _trim(self) -> None:
        """Keep only the scans of the last APPROACH_M metres."""
        if not self.buffer:
            return
        last = self.buffer[-1][1]
        keep = []
        dist = 0.0
        prev = last
        for scan, pose in reversed(self.buffer):
            dist += math.hypot(pose.x - prev.x, pose.y - prev.y)
            prev = pose
            if dist > APPROACH_M:
                break
            keep.append((scan, pose))
        self.buffer = list(reversed(keep))

    def _recentre(self) -> None:
        """Move to the place centre that the scans gathered up to here show
        (:func:`perception.detector.place_centre`), when it lies more than
        RECENTRE_M from the core the detector reported on entry (a wide
        place entered from one side), and take it as the core."""
        o = self.robot.odom
        centre = place_centre(self.buffer, (o.x, o.y), star_config())
        if centre is not None and math.dist(centre, self.core) > RECENTRE_M:
            self.goto(centre)
            self.record()
            self.core = centre

    def _open_ahead(self, star, axis: float) -> bool:
        """A star whose only way on is back where the robot came from (a dead
        end) while its own scan sees the way ahead open for more than
        DEAD_END_OPEN_M: the LPM has not yet seen the end, the travel goes on."""
        if sum(d.law in TRAVEL_LAWS for d in star.dstates) != 1:
            return False
        o = self.robot.odom
        return free_ahead(self.robot.scan, axis - o.theta) > DEAD_END_OPEN_M

    def _motion_heading(self, fallback: float, over_m: float = 1.5) -> float:
        """The arrival heading: the way the robot moved over its last ``over_m`` m (odometry
        frame), whatever the law's axis estimate says in open space; a false stop's
        excursion (``aside``) left out (after a short leg it turned the robot back)."""
        if len(self.buffer) < 2:
            return fallback
        end = self.buffer[-1][1]
        for _, pose in reversed(self.buffer):
            if id(pose) not in self.aside and math.hypot(end.x - pose.x, end.y - pose.y) >= over_m:
                return math.atan2(end.y - pose.y, end.x - pose.x)
        return fallback

    def perceive(self, arrival_heading: float | None):
        """The star of the place the robot is in (odometry frame), numbered
        from the arrival heading: the one :meth:`leave` read on arrival, or,
        at the start, from the scans where the robot stands."""
        if self.star is not None:
            return self.star
        self.record()
        self._trim()
        o = self.robot.odom
        centre = self.core if self.core is not None else (o.x, o.y)
        star = star_from_scans(self.buffer, centre, arrival_heading, star_config())
        if (star is None or not star.dstates) and seeing.TURNS_WHERE_NONE:
            # No place by the usual rules where the robot stands: a corner of a wide corridor?
            star = star_from_scans(self.buffer, centre, arrival_heading, seeing.turn_star_config())
        if star is None or not star.dstates:
            raise ExploreError(f"perception finds no place at odometry ({o.x:.2f}, {o.y:.2f})")
        return star

    def goto(self, xy: tuple[float, float], tol: float = 0.15, max_steps: int = 300) -> None:
        """Drive to a point of the place neighbourhood (odometry frame)."""
        for _ in range(max_steps):
            o = self.robot.odom
            dx, dy = xy[0] - o.x, xy[1] - o.y
            dist = math.hypot(dx, dy)
            if dist < tol:
                return
            heading = math.atan2(dy, dx)
            if angle_diff(heading, o.theta) > 0.3:
                turn_to(self.robot, heading)
                continue
            err = wrap_angle(heading - o.theta)
            self.robot.step(min(0.5, dist), 2.0 * err)
            self.record()

    def depart(self, star, dstate) -> tuple[float, float]:
        """Travel along ``dstate`` of ``star`` (the star of the place the robot
        is at) to the next place: back to the place centre, out to the
        fragment's gateway (there the corridor's walls are in reach of the
        control law, whatever open space the place has), then :meth:`leave`.
        Returns the odometric length (m) from place centre to place centre
        (the odometer from leaving the centre here to reaching the centre
        there: a property of the segment, whereas the travel alone starts at
        a gateway and ends wherever the detector fired, metres apart in a
        hall) and the arrival heading."""
        self.goto(star.center)
        start = len(self.robot.odom_trajectory) - 1
        self.detours = []
        self.goto(tuple(dstate.gateway.point))
        try:
            _, heading = self.leave(dstate.heading_rad, dstate.law)
        except BlockedAtStart:
            # The gateway lies by a wall corner (a narrow opening): the law
            # follower starts better from the place centre.
            self.goto(star.center)
            start = len(self.robot.odom_trajectory) - 1
            _, heading = self.leave(dstate.heading_rad, dstate.law)
        path = without_detours(self.robot.odom_trajectory, start, self.detours)
        return centre_to_centre(path, self.star.center), heading

    def leave(self, heading: float, law: str, max_stops: int = 12) -> tuple[float, float]:
        """Turn to ``heading`` and travel by ``law`` to the next place; return
        the odometric length (m) and the corridor axis on arrival (radians,
        odometry frame: the arrival heading), the approach scans left in the
        buffer.

        Perception's detector stops the robot where it may be entering a
        place neighbourhood; when the LPM around that point shows no place
        (a plain stretch of corridor, a door or alcove), the robot goes on
        along the same law: it made no visit there."""
        turn_to(self.robot, heading)
        self.buffer = []
        self.aside: dict[int, Pose] = {}   # the buffer's poses on false stops' excursions, by id
        self.core = None
        self.star = None
        self._detector = PlaceDetector(detector_config())
        length, axis, self.rejected = 0.0, heading, []
        for leg in range(max_stops):
            self.walled = False
            self.leg = EarlyEntry(leg > 0, self.rejected, detector_config().keep_core_m)
            result = travel(self.robot, law, self._stop, axis=axis)
            length += result.distance
            axis = self._motion_heading(result.axis)
            if result.reason == "blocked" and length >= START_BLOCKED_M:
                # The law ended at a wall before the stop test was armed again
                # (a restart within a metre or so of a hall's far wall): as at a
                # wall ahead, the LPM decides what is here.
                self.core, self.walled = (self.robot.odom.x, self.robot.odom.y), True
            else:
                _check_travel(result, law, heading, length)
            try:
                if self._arrived(axis):
                    return length, axis
            except NoPlaceAtWall as exc:
                raise ExploreError(f"{exc}: {length:.1f} m by {law} from heading {math.degrees(heading):.0f} deg "
                                   f"(heading {math.degrees(axis):.0f} deg at the wall); the map is unfinished") from exc
            turn_to(self.robot, axis)
            self._detector = PlaceDetector(detector_config())
            self.core = None
        raise ExploreError(f"no place found after {max_stops} stops along heading "
                           f"{math.degrees(heading):.0f} deg")

    def _stop(self, scan, odom) -> bool:
        """The stop test of a travel (called by :func:`sim.control.travel`
        after every step): keep the scan for the approach, and stop where the
        detector sees the robot enter a place or a wall blocks the way."""
        pscan = make_scan(scan.ranges, scan.angles, scan.max_range)
        pose = Pose(odom.x, odom.y, odom.theta)
        self.buffer.append((pscan, pose))
        state = self._detector.update(pscan, pose)
        if self.leg.says_stop((odom.x, odom.y), state.entered, state.in_place, state.core_xy):
            # Only the entry counts: in open space the detector can stay
            # "in place" for many metres, and a stop test that keeps
            # saying yes would never let the travel arm; an entry before
            # the arming of a restarted leg counts once armed (earlyentry).
            self.core = state.core_xy
            return True
        if free_ahead(scan) < WALL_AHEAD_M:
            # A wall across the way (a dead end, a corner): the robot's own
            # scan says the travel is over; the LPM decides what is here.
            self.core = (odom.x, odom.y)
            self.walled = True
            return True
        return False

    def _place_at_wall(self, axis: float):
        """The star of the place the robot is in when its control law ended at
        a wall and the LPM core nearest it is no place (a node of a hall's
        medial axis by the far wall): the nearest core within WALL_PLACE_M (of
        the robot, else of WALL_BACK_M back) whose star is a place, or a path
        ending in open space, the robot can have arrived on; else None. When
        the usual rules find none, the corner rule (``seeing.TURN_DEG``) is
        asked too (``seeing.TURNS_WHERE_NONE``): else the run ends here."""
        star = self._wall_star(axis, star_config())
        if star is None and seeing.TURNS_WHERE_NONE:
            star = self._wall_star(axis, seeing.turn_star_config())
        return star

    def _wall_star(self, axis: float, config):
        """:meth:`_place_at_wall` by the rules of ``config`` (a DetectorConfig)."""
        o = self.robot.odom
        back = (o.x - WALL_BACK_M * math.cos(axis), o.y - WALL_BACK_M * math.sin(axis))
        for centre in ((o.x, o.y), back):
            for star in stars_near(self.buffer, centre, axis, config, WALL_PLACE_M):
                if ((is_place(star, config) or star.ends_in_open_space())
                        and arrived_on(star, axis, ARRIVAL_TOL)):
                    return star
        return None

    def _arrived(self, axis: float) -> bool:
        """After a stop: when the place core lies on the travel's axis, go into
        the neighbourhood and read its star; True (the star kept) when it is
        a place the travel ends at, False (back on the way) when it is not."""
        o = self.robot.odom
        if self.core is None or _off_axis(self.core, (o.x, o.y), axis) > OFF_AXIS_M:
            self.rejected += [] if self.core is None else [self.core]
            return False
        on_axis, back_from = (o.x, o.y), len(self.robot.odom_trajectory) - 1
        before = {id(p): p for _, p in self.buffer}    # kept alive: no id is reused
        self.goto(self.core)   # into the neighbourhood: its LPM sees every gateway
        self.record()
        self._trim()
        self._recentre()
        star = star_from_scans(self.buffer, self.core, axis, star_config())
        # At a wall the control law has ended: a distinctive state. A path that
        # ends in open space there (a hall entered from its one corridor) is the
        # place, though perception alone would not call it one.
        place = is_place(star, star_config()) or (self.walled and star is not None
                                                   and star.ends_in_open_space())
        if place and not self._open_ahead(star, axis):
            self.star = star
        elif self.walled:
            self.star = self._place_at_wall(axis)
        if self.star is not None:
            if self.walled:
                self.goto(self.star.center)    # from the far wall into the place it bounds
                self.record()
            elif math.dist(self.robot.odom[:2], self.star.center) > INTO_CORE_M:
                self.star = into_core(self, self.star, axis, star_config(), ARRIVAL_TOL)
            if needs_look(self.star):   # a hall: look around before its star is believed
                self.star = look(self, self.star, axis, star_config(), ARRIVAL_TOL)
            return True
        if self.walled:
            raise NoPlaceAtWall("the travel ran into a wall where perception sees no place")
        self.rejected.append(self.core)
        self.goto(on_axis)     # no place here (a door, an alcove): back on the way
        self.detours.append((back_from, len(self.robot.odom_trajectory) - 1))
        if EXCURSION_ASIDE:   # its poses are no part of the way (_motion_heading)
            self.aside.update((id(p), p) for _, p in self.buffer if id(p) not in before)
        return False


def _check_travel(result, law: str, heading: float, length: float) -> None:
    """ExploreError unless a travel by ``law`` (from ``heading``, ``length`` m so far)
    ended at a stop; BlockedAtStart when it was blocked within START_BLOCKED_M."""
    if result.reason == "blocked" and length < START_BLOCKED_M:
        raise BlockedAtStart(f"travel by {law} at heading {math.degrees(heading):.0f} deg "
                             f"blocked after {length:.1f} m")
    if result.reason != "stop":
        raise ExploreError(f"travel by {law} at heading {math.degrees(heading):.0f} deg "
                           f"ended {result.reason} after {length:.1f} m")
