"""A place entered before the travel could stop there: stop once it can.

A travel's stop test ends it only after the travel is armed
(:func:`sim.control.travel`: ``LEAVE_DISTANCE`` m gone and ``CLEAR_RUN`` m
in a row on which the test said no), and the robot's test says yes only on
the detector's *entry* into a place (in open space it may stay "in place"
for metres; a test that kept saying yes would never arm). So when a travel
is restarted after a false stop (a core off the travel's axis, a door, an
alcove: :meth:`bridge.agents.robot.SimRobotAgent._arrived`) and the detector
enters the real junction within the first metre, that entry falls before
the arming and is never seen again: the junction is **passed unseen**, the
travel runs on to the next place, and the map doubles where the robot later
comes back to it (develop ``random-office:6:7005``: a false stop at a dead
end core 3 m off the axis, the 4-way junction entered 0.7 m later, passed
on a 21 m travel, 57 places for 30; ``random-office:5:11002`` the same at
another 4-way junction, 60 places for 25; issue 13, session 13).

:class:`EarlyEntry` watches one leg of a travel: an entry of a *restarted*
leg before the travel is armed, at a core not among the ones this travel
already rejected, is kept pending, and the stop test says yes once the
travel is armed if the detector still finds the robot in a place. The first
leg of a travel is never watched (its early entry is the place it leaves).

Metres, odometry frame.
"""
from __future__ import annotations

import math
from collections.abc import Sequence

from sim.control import CLEAR_RUN, LEAVE_DISTANCE

#: Whether a restarted leg's early entry stops the travel once it is armed.
#: Switch, ON (session 13): develop ``6:7005`` and ``5:11002`` passed their
#: junctions so. Off: only an entry made after the arming stops a travel.
STOP_EARLY_ENTRY = True
#: Metres beyond the travel's own arming distances before the pending entry
#: is said (the stop test counts the path by its own poses, one step behind
#: the travel's odometer).
ARM_MARGIN_M = 0.1


class EarlyEntry:
    """The stop test's memory over one leg of a travel (see the module).
    ``restarted``: the leg follows a false stop of the same travel;
    ``rejected``: the cores (m) the travel's false stops were at;
    ``same_m``: a core this close to a rejected one is that place."""

    def __init__(self, restarted: bool, rejected: Sequence[tuple[float, float]] = (),
                 same_m: float = 1.2):
        self.restarted = restarted and STOP_EARLY_ENTRY
        self.rejected = list(rejected)
        self.same_m = same_m
        self.gone = 0.0           # metres along this leg's poses
        self.clear = 0.0          # metres since the stop test last said yes
        self.pending: tuple[float, float] | None = None
        self._last: tuple[float, float] | None = None

    def armed(self) -> bool:
        """Whether the travel can stop by now (its arming, with ARM_MARGIN_M)."""
        return self.gone >= LEAVE_DISTANCE + ARM_MARGIN_M and self.clear >= CLEAR_RUN + ARM_MARGIN_M

    def _new_core(self, xy: tuple[float, float] | None) -> bool:
        return xy is not None and all(math.dist(xy, r) > self.same_m for r in self.rejected)

    def says_stop(self, xy: tuple[float, float], entered: bool, in_place: bool,
                  core: tuple[float, float] | None) -> bool:
        """The stop test's answer at the robot's pose ``xy`` given the
        detector's state (``entered``, ``in_place``, ``core``): yes on an
        entry (as before), and yes on a pending early entry once armed while
        the robot is still in a place. Call once per step."""
        step = 0.0 if self._last is None else math.dist(self._last, xy)
        self._last = xy
        self.gone += step
        self.clear += step
        if entered:
            if self.restarted and not self.armed() and self._new_core(core):
                self.pending = core
            self.clear = 0.0
            return True
        if self.pending is not None and in_place and self.armed() and self._new_core(core):
            self.clear = 0.0
            return True
        return False
