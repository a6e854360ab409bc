"""The wall-support band of the control-law rule: one definition for perception and the simulator.

A path fragment's control law (SPEC section 1: ``midline``, ``leftwall``,
``rightwall``, ``none``) is named from the walls beside its axis. A side *has
a wall* when a wall lies within :data:`LAW_WALL_M` of the axis; a
wall-following law also needs the other side clearly open, no wall within
:data:`LAW_OPEN_M` (else ``midline``: a corridor of borderline width, which
would otherwise read ``midline`` at one visit and ``leftwall`` at the next).
Perception's star (:mod:`perception.star`) and the simulator's ground truth
and scan law (:mod:`sim.laws`) both read these two numbers from here, so the
robot and the truth name a fragment by the same band.
"""
from __future__ import annotations

#: A wall this close to a fragment's axis (metres) supports a wall-following law on that side.
LAW_WALL_M = 1.5
#: A side is open, for ``leftwall`` / ``rightwall`` on the other side, only with no wall this close (metres).
LAW_OPEN_M = 2.0

#: The simulated robot's open side (metres) for the band above: a wall-following law of its star
#: needs no wall within this on the other side, the open range of the simulator's truth and its
#: law follower (``WIDE_LAW_OPEN_M``, :mod:`sim.laws`) instead of :data:`LAW_OPEN_M`. With 2.0 m a
#: corridor whose far wall stands 1.9-2.1 m off the axis (a 2.8 m arm read from a junction, the
#: wall beyond a notch) read ``leftwall`` at one visit and ``midline`` at the next (the wall at the
#: band's edge, seen or not by scans smeared by the heading drift of a look around), and the truth
#: names it ``midline`` (develop ``random-office:6:9001``, session 14). Raising the open range can
#: only turn a wall-following law into ``midline``. ``None``: :data:`LAW_OPEN_M` (session 13's star).
#: Log replay keeps :data:`LAW_OPEN_M`.
ROBOT_LAW_OPEN_M: float | None = 3.0

#: The wide band (metres): control laws that reach walls up to this far beside the axis
#: travel corridors up to 5 m wide (a 4 m corridor's walls stand 2 m from its axis; an
#: open hall, 6 m or more across, keeps its walls beyond 3 m). The simulated robot's
#: laws and its star use it (:mod:`sim.laws`, ``bridge.agents.robot``); the defaults
#: above stay the band of log replay.
WIDE_LAW_WALL_M = 2.5
#: The wide band's open side: no wall within this for a wall-following law (metres).
WIDE_LAW_OPEN_M = 3.0
#: The wide band's blocked range: a wall this close ahead ends the fragment (metres; the
#: end wall of a corridor stands half its width beyond its last place).
WIDE_LAW_BLOCK_M = 2.5
