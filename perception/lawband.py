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
