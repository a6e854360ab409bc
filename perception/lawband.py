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
